#pragma once
// Parameters of corner clustering and tracking (paper, Algorithm 1; DESIGN §2.3).

#include <cstdint>

namespace imd {

struct TrackerParameters {
  double max_distance_px = 5;   // D: a corner event joins the nearest cluster nearer than this
  int fifo_events = 50;         // S: events a cluster keeps, the oldest dropped first
  double refresh_s = 1.0;       // t_refresh: clusters not updated for this long are deleted
  int informative_events = 15;  // m: a cluster gives velocities from this many events
  bool to_centroid = false;     // distance to the cluster's centroid, not its most recent event
  // The line is fitted in (x, y, time_scale·t). Timestamps are exact and positions jitter, so
  // time should dominate the fit: at 1e4 px/s, 10 ms of events spread as far as 100 px do.
  double time_scale_px_per_s = 1e4;

  // Throws std::invalid_argument naming the first impossible parameter.
  void validate() const;
};

}  // namespace imd
