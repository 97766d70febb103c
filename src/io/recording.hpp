#pragma once
// A recording folder, what `imd simulate` writes and what training and evaluation read:
//
//   events.imdev    the events (native format)
//   joints.txt      encoder positions `t_us q0 ... q5` (degrees)
//   labels.imdarr   per event: 0 background, 1 moving object (simulated recordings)
//   velocity.imdarr per event: true image velocity, px/s (simulated recordings)
//   roi.txt         the object's bounding box `t_us x_min y_min x_max y_max` every 10 ms
//   meta.json       sensor, intrinsics, how it was made
//
// A recording of one's own needs events plus joints.txt or imu.txt (`t_us gx gy gz`).

#include <string>
#include <vector>

#include "events/ground_truth.hpp"

namespace imd {

struct RecordingPaths {
  std::string dir;
  std::string events() const { return dir + "/events.imdev"; }
  std::string joints() const { return dir + "/joints.txt"; }
  std::string imu() const { return dir + "/imu.txt"; }
  std::string labels() const { return dir + "/labels.imdarr"; }
  std::string velocity() const { return dir + "/velocity.imdarr"; }
  std::string roi() const { return dir + "/roi.txt"; }
  std::string meta() const { return dir + "/meta.json"; }
};

void write_roi_log(const std::string& path, const std::vector<RegionOfInterest>& roi);
std::vector<RegionOfInterest> read_roi_log(const std::string& path);

}  // namespace imd
