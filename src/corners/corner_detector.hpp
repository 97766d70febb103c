#pragma once
// The corner stage's interface: feed events in time order, get one CornerEvent per event.
// Backends (the CPU reference, Vulkan) differ in speed only: for the same events and
// parameters they give the same scores, event for event.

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
};

}  // namespace imd
