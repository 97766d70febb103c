#pragma once
// The ROS 1 node (roscpp) around a LiveNodeCore: raw messages of any event type in (a
// topic_tools::ShapeShifter hands over the bytes and the type's name), the independent events,
// objects, rviz markers and a status out. Parameters and topics: docs/ros.md. C++17, as ROS 1's
// generated message headers need.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ros/ros.h>
#include <topic_tools/shape_shifter.h>

#include "node_core/live_node_core.hpp"

namespace imd::ros1 {

// Subscribes, labels, publishes; run it with ros::spin().
class LiveNode {
 public:
  // Reads the private parameters of `private_node` and subscribes; throws std::invalid_argument
  // for a bad parameter and whatever loading the model throws.
  LiveNode(ros::NodeHandle node, ros::NodeHandle private_node);

 private:
  void on_message(const topic_tools::ShapeShifter::ConstPtr& message, const std::string& topic);
  void on_tick(const ros::WallTimerEvent&);  // the idle flush and the status's period
  void publish(const NodeOutput& out);
  void publish_status();

  ros::NodeHandle node_, private_node_;
  std::unique_ptr<LiveNodeCore> core_;
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher events_, objects_, markers_, status_;
  ros::WallTimer tick_;
  NodeOutput out_;
  std::vector<std::uint8_t> bytes_;
  std::chrono::steady_clock::time_point last_status_;
  bool backend_logged_ = false;
};

}  // namespace imd::ros1
