#pragma once
// The tracking stage's output record: a corner event of an informative cluster, with the
// velocity of the line fitted to that cluster's events.

#include <cstdint>

#include "events/event.hpp"

namespace imd {

struct FlowEvent {
  Event event;
  float vx = 0;                     // px/s
  float vy = 0;
  std::uint32_t cluster = 0;        // the cluster's id (ids are never reused)
  std::uint32_t cluster_events = 0; // events in the cluster's FIFO, this one included

  friend bool operator==(const FlowEvent&, const FlowEvent&) = default;
};
static_assert(sizeof(FlowEvent) == 32);

}  // namespace imd
