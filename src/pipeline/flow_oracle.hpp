#pragma once
// The flow oracle, for attribution on simulated recordings, which know each event's true image
// velocity: each flow event's velocity is replaced by its true velocity before classification,
// the model unchanged. What detection still misses with it is the model's (and the labels'
// inherent ambiguity: a box turning slowly moves like the room); the rest of the gap to the
// tracked flow is the flow's.

#include <cstddef>
#include <span>
#include <string>

#include "events/corner_event.hpp"
#include "events/flow_event.hpp"
#include "events/ground_truth.hpp"

namespace imd {

class FlowOracle {
 public:
  // The true velocities of the next packet's events, one per event, before the pipeline runs it.
  void begin_packet(std::span<const ImageVelocity> velocities);
  // Rewrites a run of the packet's flow events (in order); `corners` are the packet's corner
  // events, one per input event.
  void apply(std::span<const CornerEvent> corners, std::span<FlowEvent> flow);

 private:
  std::span<const ImageVelocity> velocities_;
  std::size_t next_ = 0;  // packet events walked so far
};

}  // namespace imd
