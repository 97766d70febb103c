#pragma once
// objects.csv: the object stage's tracks, one row per track per report period (10 ms by
// default), in time order:
//
//   t_us,id,state,x_min,y_min,x_max,y_max,cx,cy,vx,vy,events,confidence
//
// t_us the end of the period (integer µs); id the track (1..4294967295, event_objects.imdarr's
// number); state `tentative`, `confirmed` or `lost`; the box in pixels, inclusive (min <= max);
// the centroid in pixels and the velocity in px/s (finite decimals); events the track's events
// in the period (unsigned integer); confidence in [0, 1]. Floats are written in their shortest
// exact form, so a file read back gives the same ObjectTrack values.

#include <cstdint>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "events/object_track.hpp"
#include "io/atomic_output.hpp"

namespace imd {

// The header line of objects.csv (without its newline).
inline constexpr const char* kObjectTracksHeader = "t_us,id,state,x_min,y_min,x_max,y_max,cx,cy,vx,vy,events,confidence";

// The word objects.csv uses for a state, and back (false when the word is none of them).
const char* track_state_name(TrackState state);
bool parse_track_state(std::string_view word, TrackState& state);

// Writes objects.csv under a temporary name beside `path`; commit() renames it into place, and
// nothing is at `path` before that (destroying an uncommitted writer removes the partial file).
class ObjectTracksWriter {
 public:
  explicit ObjectTracksWriter(const std::string& path);  // writes the header
  // Appends rows, in time order. Throws std::invalid_argument (naming the file) for a row the
  // reader would refuse: id 0, min > max, a non-finite number, confidence outside [0, 1], or a
  // time before the previous row's.
  void write(std::span<const ObjectTrack> tracks);
  void commit();
  std::uint64_t count() const { return count_; }  // rows written so far
  const std::string& path() const { return out_.path(); }

 private:
  AtomicOutput out_;
  std::uint64_t count_ = 0;
  std::int64_t last_t_ = INT64_MIN;
};

// Reads a whole objects.csv. Throws FormatError naming the file and line for a bad header, a
// row with the wrong number of fields, a field that is not its kind of number (or out of its
// range), an unknown state, a box with min > max, or a time before the previous row's.
std::vector<ObjectTrack> read_object_tracks(const std::string& path);

}  // namespace imd
