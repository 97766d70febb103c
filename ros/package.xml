<?xml version="1.0"?>
<!-- imd as a ROS 1 package, so that roslaunch finds imd_ros_node: the build copies this file
     and links the node and ros/launch into build/ros-package/imd (docs/ros.md). -->
<package format="2">
  <name>imd</name>
  <version>0.1.0</version>
  <description>Independent motion detection for event cameras on moving robots: a live labeller node.</description>
  <maintainer email="maintainers@users.noreply.imd.example">imd maintainers</maintainer>
  <license>unspecified</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>topic_tools</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>geometry_msgs</depend>
</package>
