# The live labeller's middleware-free node core, and the ROS 1 node around it (docs/ros.md).
# Debian 12 packages ROS 1 (roscpp and the message packages, found through their CMake configs,
# no catkin workspace); ROS 2 is not packaged there.

add_library(imd_ros_core STATIC node_core/live_node_core.cpp node_core/message_feeder.cpp node_core/node_parameters.cpp)
target_include_directories(imd_ros_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imd_ros_core PUBLIC imd_live imd_io)

option(IMD_ROS "Build the ROS 1 node (imd_ros_node) and its test when ROS 1 is installed" ON)
if(NOT IMD_ROS)
  return()
endif()

set(IMD_ROS_PACKAGES roscpp topic_tools sensor_msgs std_msgs visualization_msgs diagnostic_msgs geometry_msgs)
set(IMD_ROS_MISSING)
foreach(package ${IMD_ROS_PACKAGES})
  find_package(${package} CONFIG QUIET)
  if(NOT ${package}_FOUND)
    list(APPEND IMD_ROS_MISSING ${package})
  endif()
endforeach()

# The node's test runs in both builds, and fails (naming what is missing) where ROS is not
# installed: CI installs it (scripts/install-deps.sh).
set(IMD_ROS_NODE ${CMAKE_BINARY_DIR}/bin/imd_ros_node)
add_test(NAME ros.node COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/ros_node_test.py
  --imd $<TARGET_FILE:imd> --node ${IMD_ROS_NODE} --package-path ${CMAKE_BINARY_DIR}/ros-package --missing "${IMD_ROS_MISSING}")
set_tests_properties(ros.node PROPERTIES TIMEOUT 180 ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")

if(IMD_ROS_MISSING)
  message(WARNING "ROS 1 not found (${IMD_ROS_MISSING}): imd_ros_node is not built and the ros.node test fails; "
                  "scripts/install-deps.sh installs ROS 1 from Debian")
  return()
endif()

set(IMD_ROS_INCLUDE_DIRS)
set(IMD_ROS_LIBRARIES)
foreach(package ${IMD_ROS_PACKAGES})
  list(APPEND IMD_ROS_INCLUDE_DIRS ${${package}_INCLUDE_DIRS})
  list(APPEND IMD_ROS_LIBRARIES ${${package}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES IMD_ROS_INCLUDE_DIRS)

# C++17: ROS 1's generated message headers use std::allocator<void>::rebind, gone in C++20. So
# the node takes the core's library only at link time, not its C++20 usage requirements
# (node_core/live_node_core.hpp is the C++17 boundary).
add_executable(imd_ros_node ros1/main.cpp ros1/live_node.cpp)
set_target_properties(imd_ros_node PROPERTIES CXX_STANDARD 17)
target_include_directories(imd_ros_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# ROS's headers are not warning-clean under -Wconversion -Wshadow.
target_include_directories(imd_ros_node SYSTEM PRIVATE ${IMD_ROS_INCLUDE_DIRS})
target_link_libraries(imd_ros_node PRIVATE $<LINK_ONLY:imd_ros_core> ${IMD_ROS_LIBRARIES})
# roslaunch finds a node through its package: build/ros-package/imd holds package.xml, the node
# and the launch files (ROS_PACKAGE_PATH=build/ros-package; docs/ros.md).
set(IMD_ROS_PACKAGE_DIR ${CMAKE_BINARY_DIR}/ros-package/imd)
add_custom_command(TARGET imd_ros_node POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IMD_ROS_PACKAGE_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/package.xml ${IMD_ROS_PACKAGE_DIR}/package.xml
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:imd_ros_node> ${IMD_ROS_PACKAGE_DIR}/imd_ros_node
  COMMAND ${CMAKE_COMMAND} -E create_symlink ${CMAKE_CURRENT_SOURCE_DIR}/launch ${IMD_ROS_PACKAGE_DIR}/launch
  VERBATIM)
