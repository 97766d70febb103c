#pragma once
// Each event's own motion, from the local surface of the latest timestamps around it: a plane
// t = a + gx·dx + gy·dy fitted to its 5×5 neighbourhood's latest same-polarity timestamps within
// a time span, refitted once without outliers; none where the event itself is an outlier of the
// first fit. Events that fire alone (background activity) stay out of the surface. The plane's gradient g (s/px) gives the normal
// flow: speed 1/|g| px/s along n = g/|g| (time grows where the edge goes). An edge only shows
// the motion across itself, so this is the component of the true flow along n.

#include <cstdint>
#include <vector>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

struct NormalFlow {
  float nx = 0, ny = 0;  // unit direction of motion across the edge
  float speed = 0;       // px/s along (nx, ny)
};

struct NormalFlowParameters {
  double span_s = 0.06;  // neighbours' timestamps older than this are not fitted
  int min_points = 6;    // fewer fitted timestamps: no flow
  // A neighbour is an outlier of the first fit when its residual exceeds this many times the
  // fit's rms residual (and 1 ms).
  double outlier_factor = 2;
  // An edge passing a pixel fires a burst of events; the surface keeps each burst's first, since
  // later ones would make the edge look faster. A burst ends after this long without an event.
  double burst_gap_s = 0.04;
  // An event enters the surface (and has a flow) only when at least this many of its 8
  // neighbours fired, with its polarity, within correlation_s: background activity fires alone.
  int min_neighbours = 1;
  double correlation_s = 0.03;
};

// The per-pixel surfaces (one per polarity) and the fit: one event at a time, in time order.
class NormalFlowEstimator {
 public:
  NormalFlowEstimator(SensorGeometry geometry, const NormalFlowParameters& parameters);
  // Writes e into its polarity's surface if it starts a burst, and fits its neighbourhood then;
  // nothing for an event within a burst, or where too few recent neighbours or a degenerate
  // plane leave the flow unknown.
  // True with the flow in `flow` (a plain out-parameter: returning an optional made the caller's
  // first read of it stall on store forwarding, a seventh of the stage's time).
  // With fit false, the surfaces are written as ever but nothing is fitted (the object stage
  // under load: the next fits see the same surface).
  bool update(const Event& e, NormalFlow& flow, bool fit = true);

 private:
  std::uint32_t width_, height_;
  NormalFlowParameters parameters_;
  // Moves base_ forward when times near the 32-bit range; times too old to matter become none.
  void rebase(std::int64_t t);
  std::int64_t span_us_, burst_gap_us_, correlation_us_;
  // Times are µs after base_ in 32 bits (half the memory of 64, so more of the surfaces stays
  // in cache), kNone where a pixel has none.
  bool started_ = false;
  std::int64_t base_ = 0;
  std::vector<std::int32_t> surface_[2];  // per pixel: the latest burst's first time
  std::vector<std::int32_t> last_[2];     // per pixel: the latest time
};

}  // namespace imd
