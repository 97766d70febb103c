#pragma once
// The corner stage's interface: feed events in time order, get one CornerEvent per event.
// Backends (the CPU reference, Vulkan) differ in speed only: for the same events and
// parameters they give the same scores, event for event.

#include <functional>
#include <span>
#include <vector>

#include "events/corner_event.hpp"
#include "events/event.hpp"

namespace imd {

// A corner stage backend: the CPU reference, the fast CPU paths, the strips, or Vulkan.
class CornerDetector {
 public:
  virtual ~CornerDetector() = default;
  // Appends one CornerEvent per input event, in order. Event i sees the surface as it is after
  // events 0..i of everything fed so far, whatever the span's size.
  virtual void process(EventSpan events, std::vector<CornerEvent>& out) = 0;
  // As process(), while beside() runs on the calling thread (another stage's work, sharing no
  // state with this one). One thread runs the two in turn; a detector with threads of its own
  // runs them at once.
  virtual void process_beside(EventSpan events, std::vector<CornerEvent>& out, const std::function<void()>& beside) {
    beside();
    process(events, out);
  }
  // The threads it runs on, the caller's included.
  virtual unsigned threads() const { return 1; }
};

}  // namespace imd
