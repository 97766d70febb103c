#pragma once
// A node's parameters, the same for a ROS 1 and a ROS 2 node: the ones that are imd run's
// options under their own names (model, threshold, ...), the further imd run options as one
// string, and the node's own (topics, sensor size, flushing, display). The middleware reads
// each by name; this turns them into imd run's words (live/live_settings.hpp parses them).
// C++17, as ROS 1's and ROS 2's generated message headers are.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace imd {

// A parameter that is an imd run option.
struct OptionParameter {
  const char* name;    // the parameter, e.g. "threshold"
  const char* option;  // imd run's option, e.g. "--threshold"
};

// model, threshold, objects, velocity, backend, threads, preset, max_wait, time_offset, latency_budget (imd
// run's names with '_' for '-'); every other imd run option goes in the string parameter
// "options".
extern const std::vector<OptionParameter> kOptionParameters;

// The node's own parameters, with their defaults.
struct NodeParameters {
  std::string events_topic = "events";        // any of the three event message types
  std::string imu_topic = "imu";              // sensor_msgs/Imu
  std::string joints_topic = "joint_states";  // sensor_msgs/JointState
  std::uint32_t width = 0, height = 0;        // the sensor's size where the messages leave it 0 (0: none given)
  std::string frame_id = "camera";            // of the published messages
  double flush_after_s = 1.0;   // wall time without input after which the stream is finished (0: never)
  double status_period_s = 1.0;  // between status messages
  double marker_scale = 0.01;    // metres per pixel in the markers (rviz)
  int queue_size = 1000;         // subscriber queues, messages
};

// A parameter's value as text (numbers in their shortest exact form, booleans true/false), or
// nullopt where it is not set.
using ParameterLookup = std::function<std::optional<std::string>(const std::string& name)>;

// imd run's words for the parameters that are set: "--model M --threshold 5 ..." and the words
// of "options" (split at spaces).
std::vector<std::string> live_arguments(const ParameterLookup& lookup);
// The node's own parameters, defaults where unset. Throws std::invalid_argument naming the
// parameter for a value that is not its type or is impossible.
NodeParameters node_parameters(const ParameterLookup& lookup);

}  // namespace imd
