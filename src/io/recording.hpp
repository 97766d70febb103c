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
// first, then events.txt, .raw, .aedat4, .dat, .h5, .hdf5, .bag, .mcap, .db3.
//
// A ROS bag is a recording too (io/bag/bag_reader.hpp): its events topic gives the events and
// its sensor_msgs/JointState or sensor_msgs/Imu topic the motion; so is a folder whose events
// are a bag and that has no joints.txt or imu.txt beside it.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "events/event_stream.hpp"
#include "events/ground_truth.hpp"
#include "io/reordering_stream.hpp"

namespace imd {

// Which topics of a bag hold the events and the motion; an empty name means the bag's only
// topic of that kind.
struct BagTopics {
  std::string events;  // dvs_msgs/EventArray, prophesee_event_msgs/EventArray or event_camera_msgs/EventPacket
  std::string imu;     // sensor_msgs/Imu
  std::string joints;  // sensor_msgs/JointState
};

// The files of a recording folder, by name.
struct RecordingPaths {
  // A folder or a bag, the bag's topics (automatic by default), and how far out of time order
  // its events may be (io/reordering_stream.hpp).
  explicit RecordingPaths(std::string recording, BagTopics bag_topics = {}, std::int64_t events_reorder_window_us = kDefaultReorderWindowUs)
      : dir(std::move(recording)), topics(std::move(bag_topics)), reorder_window_us(events_reorder_window_us) {}

  std::string dir;  // the folder, or a ROS bag
  BagTopics topics;  // where the events and the motion are when they come from a bag
  std::int64_t reorder_window_us;  // the events' reorder window, µs (0: strict order)
  // A bag or an event file itself; else the first of the names above that exists, else events.imdev.
  std::string events() const;
  // The bag the motion comes from: the recording itself, or its events bag when the folder has no
  // joints.txt, imu.txt or gyro.txt; empty for a recording with text logs.
  std::string motion_bag() const;
  std::string joints() const { return dir + "/joints.txt"; }  // encoder positions
  std::string imu() const;  // imu.txt, else gyro.txt if that exists
  std::string labels() const { return dir + "/labels.imdarr"; }      // per-event truth
  std::string velocity() const { return dir + "/velocity.imdarr"; }  // per-event true velocity
  std::string roi() const { return dir + "/roi.txt"; }               // the object's box over time
  std::string object_ids() const { return dir + "/object_ids.imdarr"; }  // per-event object truth
  std::string objects() const { return dir + "/objects.txt"; }          // each object's box over time
  std::string meta() const { return dir + "/meta.json"; }            // how a simulated recording was made
};

// The recording's events (from its bag's events topic where they are in a bag), put in order
// within its reorder window; throws FormatError naming the file when they cannot be read.
std::unique_ptr<ReorderingStream> open_recording_events(const RecordingPaths& paths);

// roi.txt: `t_us x_min y_min x_max y_max` per line, written whole or not at all.
void write_roi_log(const std::string& path, const std::vector<RegionOfInterest>& roi);
// Throws FormatError naming the file and line.
std::vector<RegionOfInterest> read_roi_log(const std::string& path);

// objects.txt: `t_us id x_min y_min x_max y_max` per line, time order, written whole or not at all.
void write_object_boxes(const std::string& path, const std::vector<ObjectBox>& boxes);
// Throws FormatError naming the file and line.
std::vector<ObjectBox> read_object_boxes(const std::string& path);

}  // namespace imd
