#include "cli/tracker_options.hpp"

namespace imd::cli {

void add_tracker_options(CLI::App& sub, TrackerParameters& p) {
  sub.add_option("--distance", p.max_distance_px, "D: a corner event joins the nearest cluster nearer than this, px");
  sub.add_option("--fifo", p.fifo_events, "S: events a cluster keeps");
  sub.add_option("--refresh", p.refresh_s, "t_refresh: clusters idle this long are deleted, s");
  sub.add_option("--informative", p.informative_events, "m: events from which a cluster gives velocities");
  sub.add_flag("--centroid", p.to_centroid, "measure distance to the cluster's centroid, not its most recent event");
  sub.add_option("--join-window", p.join_window_s, "clusters idle longer take no new events, s (0: no limit)");
  sub.add_option("--max-span", p.max_span_s, "events older than this behind a cluster's newest leave its FIFO, s (0: no limit)");
  sub.add_option("--border", p.border_px, "corner events this near the sensor's edge are not tracked, px (0: all are)");
  sub.add_option("--time-scale", p.time_scale_px_per_s, "px per second of the time axis in the line fit");
}

}  // namespace imd::cli
