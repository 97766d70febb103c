#pragma once
// The tracking stage's output record: a corner event of an informative cluster, with the
// velocity of the line fitted to that cluster's events, the time that fit spans and how
// uncertain its velocity is.

#include <cstdint>

#include "events/event.hpp"

namespace imd {

// The tracking stage's output: a corner event of an informative cluster, with the velocity of
// the line fitted to the cluster's recent events.
struct FlowEvent {
  Event event;                      // the corner event
  float vx = 0;                     // px/s, along x
  float vy = 0;                     // px/s, along y
  std::uint32_t cluster = 0;        // the cluster's id (ids are never reused)
  std::uint32_t cluster_events = 0; // events in the cluster's FIFO, this one included
  float span_s = 0;                 // the fit's events lie within [t - span_s, t]
  // The fitted velocity's covariance, (px/s)², from the fit's residuals and event count
  // (least-squares slope variance); 0 where fewer than three events make it unknown.
  float var_vx = 0;
  float cov_vxvy = 0;  // (px/s)², as var_vx
  float var_vy = 0;    // (px/s)², as var_vx
  // The fit's events within its fit span (what --span-events counts; the whole fit without a fit
  // span): a velocity from more of them is less noisy. 0 in files written before it was kept.
  std::uint32_t fit_events = 0;
  std::uint32_t reserved = 0;  // zero: the record is 56 bytes with no padding, so files are deterministic

  friend bool operator==(const FlowEvent&, const FlowEvent&) = default;  // field by field
};
static_assert(sizeof(FlowEvent) == 56);

}  // namespace imd
