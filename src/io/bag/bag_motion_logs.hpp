#pragma once
// The robot's motion sensors from a ROS bag: a sensor_msgs/Imu topic as IMU samples and a
// sensor_msgs/JointState topic as joint samples, each at its header.stamp in µs of ROS time
// (the clock imd puts a bag's events on, io/bag/bag_event_stream.hpp). Such topics are small
// (100 Hz-1 kHz), so they are read whole.

#include <string>
#include <vector>

#include "events/proprioception.hpp"

namespace imd {

// `topic` empty: the bag's only sensor_msgs/Imu topic. Gyroscope in °/s, accelerometer in g;
// sorted by time (stably: equal stamps keep the bag's order). Throws FormatError naming the
// bag (and the message's byte and field) for a topic that cannot be chosen, a bad message, a
// non-finite value, or a topic without messages.
std::vector<ImuSample> read_bag_imu(const std::string& path, const std::string& topic = "");

// `topic` empty: the bag's only sensor_msgs/JointState topic. Positions in degrees, in the
// order of the first message's names (later messages may list the same names in another
// order; without names, every message must have as many positions); sorted by time like
// read_bag_imu. `names`, when given, receives that order. Throws FormatError like read_bag_imu,
// and for a message whose joints differ from the first's.
std::vector<JointSample> read_bag_joints(const std::string& path, const std::string& topic = "",
                                         std::vector<std::string>* names = nullptr);

}  // namespace imd
