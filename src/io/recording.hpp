#pragma once
// A recording folder, what `imd simulate` writes and what training and evaluation read:
//
//   events.imdev    the events (native format)
//   joints.txt      encoder positions `t_us q0 ... q5` (degrees)
//   labels.imdarr   per event: 0 background, 1 the object while it moves (simulated recordings)
//   velocity.imdarr per event: true image velocity, px/s (simulated recordings)
//   object_ids.imdarr per event: 0 background, else which object (1..N) while it moves (simulated)
//   objects.txt     each object's box `t_us id x_min y_min x_max y_max` every 10 ms while it is in
//                   view and moves (simulated recordings); each box holds for that period
//   roi.txt         the moving object's box `t_us x_min y_min x_max y_max` every 10 ms while it
//                   moves; each box holds for that period (the smallest gap between two lines)
//   meta.json       sensor, intrinsics, how it was made
//
// A recording of one's own needs events plus joints.txt or imu.txt (`t_us gx gy gz`, or
// gyro.txt). Its events may be in any format imd reads, named events.EXT: events.imdev
// first, then events.txt, .raw, .aedat4, .dat, .h5, .hdf5.

#include <string>
#include <vector>

#include "events/ground_truth.hpp"

namespace imd {

// The files of a recording folder, by name.
struct RecordingPaths {
  std::string dir;  // the folder
  std::string events() const;  // the first of the names above that exists; else events.imdev
  std::string joints() const { return dir + "/joints.txt"; }  // encoder positions
  std::string imu() const;  // imu.txt, else gyro.txt if that exists
  std::string labels() const { return dir + "/labels.imdarr"; }      // per-event truth
  std::string velocity() const { return dir + "/velocity.imdarr"; }  // per-event true velocity
  std::string roi() const { return dir + "/roi.txt"; }               // the object's box over time
  std::string object_ids() const { return dir + "/object_ids.imdarr"; }  // per-event object truth
  std::string objects() const { return dir + "/objects.txt"; }          // each object's box over time
  std::string meta() const { return dir + "/meta.json"; }            // how a simulated recording was made
};

// roi.txt: `t_us x_min y_min x_max y_max` per line, written whole or not at all.
void write_roi_log(const std::string& path, const std::vector<RegionOfInterest>& roi);
// Throws FormatError naming the file and line.
std::vector<RegionOfInterest> read_roi_log(const std::string& path);

// objects.txt: `t_us id x_min y_min x_max y_max` per line, time order, written whole or not at all.
void write_object_boxes(const std::string& path, const std::vector<ObjectBox>& boxes);
// Throws FormatError naming the file and line.
std::vector<ObjectBox> read_object_boxes(const std::string& path);

}  // namespace imd
