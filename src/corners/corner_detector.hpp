#pragma once
// The corner stage's interface: feed events in time order, get one CornerEvent per event.
// Backends (the CPU reference, Vulkan) differ in speed only: for the same events and
// parameters they give the same scores, event for event.

#include <cstddef>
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
  // As process(), into out[i] for event i (out as long as events: the caller's memory, reused
  // without being cleared), the events taken in chunks of chunk_events (the last may be
  // shorter), while beside(k) runs on the calling thread for k = 0 .. chunks, in order (another
  // stage's work, sharing no state with this one): beside(0) first, and beside(k) once the
  // corners of chunks 0 .. k - 1 are all in `out`, which it may read. One thread runs them in
  // turn; a detector with threads of its own finds the chunks' corners meanwhile, the calling
  // thread helping while beside has nothing to do. An exception from beside ends the call, the
  // packet's corners still all found. Throws std::invalid_argument for chunk_events 0 or an
  // `out` of another length.
  virtual void process_in_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out,
                                 const std::function<void(std::size_t)>& beside);
  // The threads it runs on, the caller's included.
  virtual unsigned threads() const { return 1; }

 protected:
  // Throws std::invalid_argument for impossible process_in_chunks arguments.
  static void check_chunks(EventSpan events, std::size_t chunk_events, std::span<CornerEvent> out);
};

}  // namespace imd
