#pragma once
// Moving objects as tracks over time: at each refresh the active cells of the support grid are
// grouped into blobs (8-connected), each blob joins the track whose predicted box it overlaps
// (or starts a tentative one), and a track's state follows its support with hysteresis:
// confirmed only after lasting support, coasting on its velocity (lost) through short gaps. The
// temporal support is what keeps a few stray background cells from becoming detections.

#include <cstdint>
#include <optional>
#include <vector>

#include "events/object_track.hpp"
#include "objects/object_parameters.hpp"
#include "objects/support_grid.hpp"

namespace imd {

class ObjectTracker {
 public:
  explicit ObjectTracker(const ObjectParameters& parameters);
  // Regroups the grid's active cells at time t (µs) and updates the tracks.
  void update(const SupportGrid& grid, std::int64_t t);
  // The confirmed track an event at (x, y) in `cell` belongs to since the last update (0 none):
  // its cell is one of the track's blobs', or with fill_boxes lies in a blob's box, and the
  // event lies in the box of that blob's evidence.
  std::uint32_t track_at(int cell, int x, int y) const {
    if (static_cast<std::size_t>(cell) >= cell_claim_.size() || cell_claim_[static_cast<std::size_t>(cell)] < 0) return 0;
    const Blob& b = blobs_[static_cast<std::size_t>(cell_claim_[static_cast<std::size_t>(cell)])];
    return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1 ? b.track : 0;
  }
  std::uint32_t tracks_started() const { return next_id_ - 1; }  // tentative ones included
  bool idle() const { return tracks_.empty(); }                  // no live track
  // An independent flow event at time t in `cell` with its velocity (px/s): a vote for the track
  // the cell is part of, and a measurement of that track's velocity.
  void count_flow_label(int cell, std::int64_t t, double vx, double vy);
  // An event of track `id` at (x, y) in the current report period.
  void count_event(std::uint32_t id, int x, int y);
  // Appends one row per live track for the period ending at t, and starts the next period.
  void report(std::int64_t t, std::vector<ObjectTrack>& out);

 private:
  struct Ended {
    std::uint32_t id;
    double x_min, y_min, x_max, y_max;
    std::int64_t t;
  };
  struct Track {
    std::uint32_t id = 0;
    TrackState state = TrackState::tentative;
    std::int64_t first_support = 0, last_support = 0, last_update = 0, lost_since = 0;
    bool was_confirmed = false;
    bool absorbed = false;  // a track confirmed where it was lost took its id: it ends
    // The union of its boxes while confirmed and supported: where it is remembered when it ends
    // (a lost track's own box shrinks with its last blobs, and an object that pauses comes back
    // elsewhere on itself).
    bool seen = false;
    double seen_x_min = 0, seen_y_min = 0, seen_x_max = 0, seen_y_max = 0;
    double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  // box at last_update, px
    double cx = 0, cy = 0;                              // evidence centroid at last_update, px
    // px/s: its flow events' velocities, averaged over time (a blob's centroid moves with its
    // shape, the flow events' line fits do not).
    double vx = 0, vy = 0;
    bool has_velocity = false;
    std::vector<std::int64_t> flow_labels;  // times of its latest independent flow events
    // This report period's events.
    std::uint32_t period_events = 0;
    int px_min = 0, py_min = 0, px_max = -1, py_max = -1;
    double sum_x = 0, sum_y = 0;
  };
  struct Blob {
    int c_min, r_min, c_max, r_max;
    double evidence = 0, sum_x = 0, sum_y = 0;
    int x0 = INT32_MAX, y0 = INT32_MAX, x1 = INT32_MIN, y1 = INT32_MIN;  // its evidence's box, pixels
    std::uint32_t track = 0;
    bool starts_track = false;  // it started its track this refresh
  };
  Track* find(std::uint32_t id);
  // The lost track, or else the ended one (within reidentify_s), most of this box lies in: taken
  // (the lost one marked absorbed).
  std::optional<Ended> reidentify(double x0, double y0, double x1, double y1);
  void merge_overlapping();
  std::vector<Ended> ended_;  // confirmed tracks that ended lately
  void find_blobs(const SupportGrid& grid);

  ObjectParameters parameters_;
  std::int64_t confirm_us_, gap_us_, coast_us_, flow_window_us_, hold_us_, reidentify_us_;
  std::uint32_t next_id_ = 1;
  std::vector<Track> tracks_;
  std::vector<Blob> blobs_;
  std::vector<int> cell_blob_;              // per cell: its blob's index, −1 none
  std::vector<int> cell_claim_;             // per cell: the confirmed track's blob it belongs to, −1 none
  std::vector<int> stack_;
  int rows_ = 1;  // the grid's
};

}  // namespace imd
