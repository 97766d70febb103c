#pragma once
// Corner clustering and tracking (paper, Algorithm 1; DESIGN §2.3): each corner event joins the
// nearest cluster within D pixels or starts one; a cluster keeps its last S events and fits a
// line to them in (x, y, t) for its velocity; clusters idle for t_refresh are deleted. imd's
// defaults add flow that tracks (TrackerParameters): informative clusters are matched where
// their line puts them at the event's time, the fit covers a recent span of the FIFO, and
// events off the line stay out of it, a run of them restarting the fit (a change of velocity).
//
// Clusters sit in grids by their position, so finding the nearest looks at nine cells of each
// whatever the number of clusters: clusters matched where they are in cells D wide, those matched
// where their line puts them (predicted positions) in cells 3D wide. A moving cluster its line
// has carried out of reach for good leaves its grid until it expires. An idle-ordered list makes
// expiry O(1) per cluster. Storage is pooled: nothing is allocated per event once the pool has
// grown.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "events/corner_event.hpp"
#include "events/flow_event.hpp"
#include "events/ground_truth.hpp"
#include "events/sensor_geometry.hpp"
#include "tracking/line_fit.hpp"
#include "tracking/tracker_parameters.hpp"

namespace imd {

// The tracking stage (paper, Algorithm 1): greedy corner clusters whose line fits give each corner
// event of an informative cluster a velocity.
class CornerTracker {
 public:
  // A live cluster as active_clusters() reports it.
  struct Cluster {
    std::uint32_t id = 0;                   // never reused
    int events = 0;                         // in its FIFO
    bool informative = false;               // events >= m
    std::optional<ImageVelocity> velocity;  // of the line through its events, if not degenerate
    // Its position: the most recent event, the centroid, or (predicted positions) where its line
    // was at its most recent event.
    double x = 0;
    double y = 0;                           // as x
    std::int64_t last_t = 0;                // when it was last updated, µs
    std::int64_t fit_start_t = 0;           // the oldest event in its fit, µs
    LineFit::Centroid anchor;               // where its line passes (with a velocity)
    LineFit::VelocityCovariance covariance; // of the velocity (with a velocity; zero if unknown)
    // Where its line puts it at time t (with a velocity).
    std::array<double, 2> line_at(std::int64_t t_us) const { return anchor.moved(*velocity, t_us); }
  };
  // What the tracker has done so far.
  struct Statistics {
    std::uint64_t corner_events = 0;     // corner events fed
    std::uint64_t flow_events = 0;       // flow events given out
    std::uint64_t clusters_created = 0;  // clusters started
    std::uint64_t clusters_expired = 0;  // clusters deleted after t_refresh idle
    std::uint64_t border_events = 0;  // corner events left untracked near the sensor's edge
    double active_sum = 0;  // active clusters summed over corner events: the mean is active_sum / corner_events
  };

  // Throws std::invalid_argument naming the first impossible parameter.
  CornerTracker(SensorGeometry geometry, const TrackerParameters& parameters);

  // Feeds events in time order; those not flagged as corners are skipped. Appends a FlowEvent
  // for each corner event whose cluster is informative and has a velocity.
  void process(std::span<const CornerEvent> events, std::vector<FlowEvent>& out);
  // Deletes the clusters idle for t_refresh at time t (as an event at t would).
  void advance_to(std::int64_t t_us);
  // The clusters alive now, in no particular order.
  std::vector<Cluster> active_clusters() const;
  std::size_t active_count() const { return active_; }          // the clusters alive now
  const Statistics& statistics() const { return statistics_; }  // so far

 private:
  static constexpr std::uint32_t kNone = ~0u;
  // What the search for the nearest cluster reads of one, kept in its grid cell: a search then
  // reads the cells' memory in order, not each candidate's slot (a cache miss each). The anchor
  // and velocity are read in the moving grid only.
  struct Probe {
    LineFit::Centroid anchor;
    ImageVelocity velocity;
    double x = 0, y = 0;
    std::int64_t last_t = 0;
    std::uint32_t id = 0, slot = 0;
  };
  // Cells of one size over the sensor, each holding the probes of the clusters placed there.
  struct Grid {
    Grid(SensorGeometry geometry, double cell_size);
    std::size_t cell_of(double x, double y) const;
    double cell_size;
    int columns, rows;
    std::vector<std::vector<Probe>> cells;
  };
  // The nearest so far: the smallest squared distance below D², ties to the smaller id.
  struct Nearest {
    std::uint32_t slot = kNone, id = 0;
    double d2;
    void consider(double d2_candidate, std::uint32_t slot_candidate, std::uint32_t id_candidate) {
      if (d2_candidate < d2 || (d2_candidate == d2 && slot != kNone && id_candidate < id)) {
        slot = slot_candidate;
        id = id_candidate;
        d2 = d2_candidate;
      }
    }
  };
  // A pooled cluster: its state, fit, FIFO position, grid cell and idle-list links.
  struct Slot {
    explicit Slot(double time_scale) : fit(time_scale), recent(time_scale) {}
    Cluster state;
    LineFit fit;
    // The fit's events within fit_span_s of the newest, those from FIFO event recent_skip on (for
    // the agreement test; kept only with one).
    LineFit recent;
    int head = 0;                 // FIFO index of the oldest event
    int fit_skip = 0;             // FIFO events before the fit's window (older than its span)
    int recent_skip = 0;          // FIFO events before `recent`'s, at least fit_skip
    std::int64_t span_us = 0;     // the fit span now (longer with a fit travel), µs
    int outlier_run = 0;          // events off the line in a row
    double drift_x = 0, drift_y = 0;  // the fit's new events' running mean offset from its line
    int since_rebase = 0;         // events added since the fit's origin last moved
    double sum_x = 0, sum_y = 0;  // for the centroid
    std::size_t cell = 0, cell_index = 0;
    bool placed = false;  // in a grid
    bool moving = false;  // in the moving grid (matched where its line puts it), not the still one
    std::uint32_t older = kNone, newer = kNone;
  };

  // The nearest cluster that event (x, y, t) can join, or kNone; takes out of the moving grid the
  // clusters it finds out of reach for good.
  std::uint32_t nearest(double x, double y, std::int64_t t);
  // Event e's offset from the cluster's line at its time, which the outlier and drift tests
  // read; none without a line, or with neither test on.
  std::optional<std::array<double, 2>> offset_from_line(const Cluster& c, const Event& e) const;
  // Whether that offset puts the event off the line (robust fit); false without one.
  bool off_line(const std::optional<std::array<double, 2>>& offset) const;
  // Index into fifo_ and in_fit_ of the cluster's i-th FIFO event, the oldest being 0.
  std::size_t fifo_index(std::uint32_t slot, int i) const;
  void drop_oldest(std::uint32_t slot);
  void refit(std::uint32_t slot);  // the fit again from its window's events that are in it
  // The fit span for a cluster moving as c does: the time it takes to travel fit_travel_px,
  // within fit_span_s..fit_span_max_s.
  std::int64_t span_for(const Cluster& c) const;
  // Moves `recent`'s window up to the fit's and to the fit span before t.
  void trim_recent(std::uint32_t slot, std::int64_t t);
  // With a fit the travel lengthened: restarts it from its events within the fit span when the
  // line through those disagrees with it (fit_agreement).
  void keep_fit_if_it_agrees(std::uint32_t slot);
  // How many of the slot's fit events lie within its fit span before t (all of them without a
  // fit span).
  int fit_events_in_span(std::uint32_t slot, std::int64_t t) const;
  std::uint32_t create(std::int64_t t);
  void expire(std::uint32_t slot);
  // Adds e to the cluster; returns whether it joined the fit.
  bool append(std::uint32_t slot, const Event& e);
  // Moves the slot's drift by an inlier's offset; true when it has gone past drift_px.
  bool drifted(Slot& slot, const std::optional<std::array<double, 2>>& offset) const;
  // The fit again from its FIFO's last n events (a change of velocity); the drift starts over.
  void restart_fit(std::uint32_t slot, int n);
  void place(std::uint32_t slot, bool moving);  // into the cell of its position in the grid named
  Probe probe_of(std::uint32_t slot) const;
  void unplace(std::uint32_t slot);  // out of its grid, if in one
  void touch(std::uint32_t slot);  // to the newest end of the idle list
  Grid& grid(bool moving) { return moving ? moving_ : still_; }

  SensorGeometry geometry_;
  TrackerParameters parameters_;
  std::int64_t refresh_us_, join_window_us_, max_span_us_;
  // Clusters matched where they are (no velocity, or positions not predicted): a candidate lies
  // within D of the event, so cells D wide. Clusters matched where their line puts them: a
  // candidate's predicted position lies within 2D of where its grid holds it (farther, the
  // search skips it), so cells 3D wide.
  Grid still_, moving_;
  std::vector<Slot> slots_;
  std::vector<Event> fifo_;  // slots_.size() x S ring buffers
  std::vector<std::uint8_t> in_fit_;  // per FIFO entry: 1 if it is in the cluster's fit
  std::int64_t fit_span_us_;
  bool tracks_flow_;  // a fit span or a robust fit: the fit's own minimum of events applies
  bool agreement_;    // the agreement test is on: a fit travel lengthens a fit span
  std::vector<std::uint32_t> free_;
  std::uint32_t oldest_ = kNone, newest_ = kNone;  // the idle list, least recently updated first
  std::uint32_t next_id_ = 0;
  std::size_t active_ = 0;
  std::int64_t now_ = INT64_MIN;
  Statistics statistics_;
};

}  // namespace imd
