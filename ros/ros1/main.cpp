// imd_ros_node: the ROS 1 live labeller (ros/ros1/live_node.hpp; docs/ros.md).

#include <exception>

#include <ros/ros.h>

#include "ros1/live_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "imd");
  try {
    imd::ros1::LiveNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("imd: %s", e.what());
    return 1;
  }
  return 0;
}
