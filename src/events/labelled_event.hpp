#pragma once
// The classification stage's output record: a flow event, its Mahalanobis distance to the
// ego-motion prediction, and whether that makes it independent motion.

#include <cstdint>

#include "events/flow_event.hpp"

namespace imd {

struct LabelledEvent {
  FlowEvent flow;
  float distance = 0;        // Mahalanobis distance to the predicted flow; infinite before any velocity sample
  std::uint32_t independent = 0;  // 1: distance > T

  friend bool operator==(const LabelledEvent&, const LabelledEvent&) = default;
};
static_assert(sizeof(LabelledEvent) == 64);

}  // namespace imd
