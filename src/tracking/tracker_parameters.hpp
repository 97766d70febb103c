#pragma once
// Parameters of corner clustering and tracking (paper, Algorithm 1; DESIGN §2.3).

#include <cstdint>

namespace imd {

// The tracking stage's parameters (paper, Algorithm 1), with imd's defaults.
struct TrackerParameters {
  double max_distance_px = 5;   // D: a corner event joins the nearest cluster nearer than this
  int fifo_events = 50;         // S: events a cluster keeps, the oldest dropped first
  double refresh_s = 1.0;       // t_refresh: clusters not updated for this long are deleted
  int informative_events = 15;  // m: a cluster gives velocities from this many events
  bool to_centroid = false;     // distance to the cluster's centroid, not its most recent event
  // A cluster idle longer than this takes no new events (it still lives until t_refresh). 0: no
  // limit, the paper's rule. In scenes rich in corners moving alike, a corner trailing another
  // along the same path otherwise joins the first one's idle cluster and the fit spans both.
  double join_window_s = 0;
  // Events older than this relative to a cluster's newest leave its FIFO early (0: only the
  // count S limits it, the paper's rule), so that a fit never spans a change of velocity.
  double max_span_s = 0;
  // Corner events this near the sensor's edge are not tracked (imd's default 6, chosen on the
  // accuracy benchmark; 0: all are, the paper's rule). A window clipped by the edge sees the
  // edge as an image edge, so an image edge crossing it makes a corner that sticks to the
  // border and moves only along it.
  int border_px = 6;
  // The line is fitted in (x, y, time_scale·t). Timestamps are exact and positions jitter, so
  // time should dominate the fit: at 1e4 px/s, 10 ms of events spread as far as 100 px do.
  double time_scale_px_per_s = 1e4;

  // Flow that tracks (imd's defaults, chosen on the accuracy benchmark; all off in the paper's
  // rule, TrackerParameters::paper()). Informative clusters are matched at their
  // position predicted at the event's time (the fitted line's centroid moved by its velocity),
  // not at their last event, so that a corner is found where it has moved to.
  bool predict_position = true;
  // The line is fitted to the cluster's events of the last fit_span_s only, keeping at least
  // fit_min_events (0: the whole FIFO); the cluster still becomes informative by its FIFO (m).
  // 0.12 s, chosen on the accuracy benchmark with the fit travel, which keeps slow fits long
  // (0.2 s before it).
  double fit_span_s = 0.12;
  int fit_min_events = 8;  // see fit_span_s
  // A slow cluster's fit span lengthens to the time it takes to travel this far at its fitted
  // speed, up to fit_span_max_s (0, or without a fit span: always fit_span_s; 12 chosen on the
  // accuracy benchmark with fit_agreement, 0 in the paper's rule). A line fit's velocity error is its
  // position jitter over the distance it spans: a slow corner's fit over fit_span_s spans too
  // little travel to tell its speed well.
  double fit_travel_px = 12;
  double fit_span_max_s = 0.5;  // see fit_travel_px
  // A fit the travel lengthened keeps its events older than fit_span_s only while it agrees with
  // the line through its events within fit_span_s: when the two velocities differ by more than
  // fit_agreement standard deviations of the latter (its fit covariance), the fit restarts from
  // those recent events (0: no test; 4 chosen on the accuracy benchmark, 0 in the paper's rule).
  // At a turn of the head the background slows, so its fits would lengthen over the turn just
  // when its velocity changes most.
  double fit_agreement = 4;
  // A cluster gives flow events only while at least this many of its fit's events lie within the
  // fit span (0: always). A sparse corner's fit reaches back to older events, of an older
  // velocity, and such corners carried most of the background labelled independent (chosen on
  // the accuracy benchmark; 0 in the paper's rule, which has no fit span). The cluster still
  // tracks and trains as before.
  int span_events = 20;
  // An event farther than outlier_px from the line's position at its time stays out of the fit
  // and gives no flow event (0: every event joins the fit); break_events such events in a row
  // mean the velocity changed, and the fit restarts from them.
  double outlier_px = 2.0;
  int break_events = 4;  // see outlier_px
  // A change of velocity shows first as the fit's new events drifting to one side of its line,
  // while each still lies within outlier_px: when their running mean offset from the line (each
  // event weighing drift_weight) is farther than drift_px, the fit restarts from the last
  // break_events events (0: only outliers restart it). A box that starts to move at 44 px/s
  // takes 45 ms to leave a 2 px outlier distance, and its events meanwhile get the old velocity.
  double drift_px = 0;
  double drift_weight = 0.25;  // see drift_px

  // The paper's rule (Algorithm 1; D = 5, S = 50, m = 15, t_refresh = 1 s), nothing added.
  static TrackerParameters paper() {
    TrackerParameters p;
    p.predict_position = false;
    p.fit_span_s = 0;
    p.outlier_px = 0;
    p.border_px = 0;
    p.span_events = 0;
    p.fit_travel_px = 0;
    p.fit_agreement = 0;
    return p;
  }

  // Throws std::invalid_argument naming the first impossible parameter.
  void validate() const;
};

}  // namespace imd
