#pragma once
// The classification stage's output record: a flow event, its Mahalanobis distance to the
// ego-motion prediction, and whether that makes it independent motion.

#include <cstdint>

#include "events/flow_event.hpp"

namespace imd {

// The pipeline's output: a flow event, its distance to the ego-motion model's prediction and its
// label.
struct LabelledEvent {
  FlowEvent flow;            // the flow event
  float distance = 0;        // Mahalanobis distance to the predicted flow; infinite before any velocity sample
  std::uint32_t independent = 0;  // 1: distance > T

  friend bool operator==(const LabelledEvent&, const LabelledEvent&) = default;  // field by field
};
static_assert(sizeof(LabelledEvent) == 64);

}  // namespace imd
