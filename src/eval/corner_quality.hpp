#pragma once
// How well corner events match the true corners of a scene: the fraction of corner events near
// a true corner (beside the same fraction of all events, the level chance gives), and the
// fraction of true corner tracks that get corner events.
//
// Feed it frame by frame: the true corners at time t_k, then the events nearest in time to t_k.

#include <cstdint>
#include <span>
#include <vector>

#include "events/corner_event.hpp"
#include "events/ground_truth.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

struct CornerQuality {
  std::uint64_t events = 0, corner_events = 0;
  double corner_events_near = 0;  // fraction of corner events within the radius of a true corner
  double events_near = 0;         // the same for every event: what chance alone gives
  std::uint64_t tracks = 0;       // true corners visible for at least the minimum number of frames
  double tracks_detected = 0;     // fraction of them with a corner event within the radius
  double windows_detected = 0;    // fraction of (track, time window) pairs, visible, with one
};

class CornerQualityMeter {
 public:
  // radius_px: how near counts; frames_per_window: frames per time window of windows_detected.
  CornerQualityMeter(SensorGeometry geometry, double radius_px = 2.0, int frames_per_window = 10);
  void add_frame(const std::vector<TrueCorner>& truth, std::span<const CornerEvent> events);
  CornerQuality result(int min_visible_frames) const;

 private:
  struct Track {
    int visible_frames = 0;
    bool detected = false;
    std::int64_t window = -1;  // the last window it was visible in
    bool window_detected = false;
  };
  void close_window(Track& track);

  SensorGeometry geometry_;
  double radius_;
  int frames_per_window_;
  std::int64_t frame_ = 0;
  int cell_;                                      // grid cell side, px
  int columns_, rows_;
  std::vector<std::vector<int>> grid_;            // per cell: indices into the frame's truth
  std::vector<Track> tracks_;
  std::uint64_t events_ = 0, corner_events_ = 0, events_near_ = 0, corner_events_near_ = 0;
  std::uint64_t windows_ = 0, windows_detected_ = 0;
};

}  // namespace imd
