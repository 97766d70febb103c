#include "cli/tracker_options.hpp"

#include "cli/given_option.hpp"
#include "cli/option_values.hpp"

namespace imd::cli {

TrackerParameters TrackerArgs::resolved(bool paper) const {
  TrackerParameters p = parameters;
  if (paper) {
    const TrackerParameters rule = TrackerParameters::paper();
    if (!given(app, "--predict-position")) p.predict_position = rule.predict_position;
    if (!given(app, "--fit-span")) p.fit_span_s = rule.fit_span_s;
    if (!given(app, "--outlier")) p.outlier_px = rule.outlier_px;
    if (!given(app, "--border")) p.border_px = rule.border_px;
    if (!given(app, "--span-events")) p.span_events = rule.span_events;
    if (!given(app, "--fit-travel")) p.fit_travel_px = rule.fit_travel_px;
    if (!given(app, "--fit-agreement")) p.fit_agreement = rule.fit_agreement;
  }
  p.validate();
  return p;
}

void add_tracker_options(CLI::App& sub, TrackerArgs& a) {
  a.app = &sub;
  TrackerParameters& p = a.parameters;
  sub.add_option("--distance", p.max_distance_px, "D: a corner event joins the nearest cluster nearer than this, px")
      ->check(number_within(0.5, 1000, "px"));
  sub.add_option("--fifo", p.fifo_events, "S: events a cluster keeps")
      ->check(integer_within(2, 100000));
  sub.add_option("--refresh", p.refresh_s, "t_refresh: clusters idle this long are deleted, s")
      ->check(number_within(1e-6, 3600, "s"));
  sub.add_option("--informative", p.informative_events, "m: events from which a cluster gives velocities")
      ->check(integer_within(2, 100000));
  sub.add_flag("--centroid", p.to_centroid, "measure distance to the cluster's centroid, not its most recent event");
  sub.add_option("--join-window", p.join_window_s, "clusters idle longer take no new events, s (0: no limit)")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--max-span", p.max_span_s, "events older than this behind a cluster's newest leave its FIFO, s (0: no limit)")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--border", p.border_px, "corner events this near the sensor's edge are not tracked, px (default 6; 0: all are, paper)")
      ->check(integer_within(0, 1000));
  sub.add_option("--time-scale", p.time_scale_px_per_s, "px per second of the time axis in the line fit")
      ->check(number_within(0.001, 1e9, "px/s"));
  sub.add_flag("--predict-position,!--no-predict-position", p.predict_position,
               "match informative clusters where their line puts them at the event's time (default; paper: off)");
  sub.add_option("--fit-span", p.fit_span_s, "fit the line to the cluster's events of the last S seconds (default 0.12; 0: the whole FIFO, paper)")
      ->check(number_within(0, 3600, "s"));
  sub.add_option("--fit-travel", p.fit_travel_px,
                 "lengthen a slow cluster's fit span to the time it takes to travel this far, px (default 12; 0: always --fit-span, paper)")
      ->check(number_within(0, 10000, "px"));
  sub.add_option("--fit-span-max", p.fit_span_max_s, "the longest fit span a --fit-travel gives, s")
      ->check(number_within(1e-6, 3600, "s"));
  sub.add_option("--fit-agreement", p.fit_agreement,
                 "a fit the travel lengthened restarts from its events within --fit-span when their velocity differs from it by more "
                 "than this many of their standard deviations (default 4; 0: no test, paper)")
      ->check(number_within(0, 1e6));
  sub.add_option("--fit-min", p.fit_min_events, "events the fit keeps at least, whatever its span")
      ->check(integer_within(3, 100000));
  sub.add_option("--span-events", p.span_events,
                 "flow only from clusters with at least this many fit events within --fit-span (default 20; 0: always, paper)")
      ->check(integer_within(0, 100000));
  sub.add_option("--outlier", p.outlier_px,
                 "events farther than this from the line stay out of the fit and give no flow, px (0: none, paper)")
      ->check(number_within(0, 10000, "px"));
  sub.add_option("--break-events", p.break_events, "that many outliers in a row restart the fit (a change of velocity)")
      ->check(integer_within(1, 100000));
  sub.add_option("--drift", p.drift_px,
                 "restart the fit from the last --break-events events when its new events' running mean offset from the line passes this, px "
                 "(0: off, default and paper)")
      ->check(number_within(0, 10000, "px"));
  sub.add_option("--drift-weight", p.drift_weight, "each event's weight in that running mean")
      ->check(number_within(1e-6, 1));
}

}  // namespace imd::cli
