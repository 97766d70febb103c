#pragma once
// The object stage's output record: one independently moving object as tracked at one time,
// what objects.csv holds a row of (one per track per report period, 10 ms by default).

#include <cstdint>

namespace imd {

// How sure the tracker is of a track: tentative until its support has lasted, confirmed while
// it lasts, lost while it coasts on its motion model without support (then it ends).
enum class TrackState : std::uint8_t { tentative = 0, confirmed = 1, lost = 2 };

struct ObjectTrack {
  std::int64_t t = 0;          // µs: the end of the period this row describes
  std::uint32_t id = 0;        // the track, 1..N, never reused (event_objects.imdarr's number)
  TrackState state = TrackState::tentative;
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;  // the box, pixels, inclusive
  float cx = 0, cy = 0;        // centroid of its events in the period, pixels
  float vx = 0, vy = 0;        // px/s
  std::uint32_t events = 0;    // its events in the period
  float confidence = 0;        // in [0, 1]
  friend bool operator==(const ObjectTrack&, const ObjectTrack&) = default;  // field by field
};

}  // namespace imd
