#include "pipeline/recording_velocities.hpp"

#include <filesystem>
#include <stdexcept>

#include "io/bag/bag_motion_logs.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/bag/ros_messages.hpp"
#include "io/proprioception_logs.hpp"

namespace imd {

VelocitySourceKind parse_velocity_source(const std::string& name) {
  if (name == "auto") return VelocitySourceKind::automatic;
  if (name == "encoders") return VelocitySourceKind::encoders;
  if (name == "gyro") return VelocitySourceKind::gyro;
  throw std::invalid_argument("velocity source \"" + name + "\": expected auto, encoders or gyro");
}

namespace {

template <typename Sample>
void shift(std::vector<Sample>& log, std::int64_t offset_us) {
  for (Sample& s : log) s.t += offset_us;
}

// Whether `topics` has one of `type` (or the named one, when a name is given).
bool has_topic(const std::vector<BagTopic>& topics, const char* type, const std::string& name) {
  for (const BagTopic& t : topics)
    if (name.empty() ? t.type == type : t.name == name) return true;
  return false;
}

RecordingVelocities bag_velocities(const RecordingPaths& paths, const std::string& bag, VelocitySourceKind kind,
                                   const AdaptiveWindowParameters& estimator, std::int64_t time_offset_us) {
  if (kind == VelocitySourceKind::automatic) {
    // One opening for both questions: an unindexed bag is read through to list its topics.
    const std::unique_ptr<BagReader> reader = open_bag(bag);
    if (has_topic(reader->topics(), kJointState, paths.topics.joints)) kind = VelocitySourceKind::encoders;
    else if (has_topic(reader->topics(), kImu, paths.topics.imu)) kind = VelocitySourceKind::gyro;
    else throw std::runtime_error(bag + ": no sensor_msgs/JointState or sensor_msgs/Imu topic: the robot's velocity is needed");
  }
  if (kind == VelocitySourceKind::encoders) {
    std::vector<JointSample> log = read_bag_joints(bag, paths.topics.joints);
    shift(log, time_offset_us);
    return {encoder_velocities(log, estimator), "encoders"};
  }
  std::vector<ImuSample> log = read_bag_imu(bag, paths.topics.imu);
  shift(log, time_offset_us);
  return {gyro_velocities(log), "gyro"};
}

}  // namespace

RecordingVelocities recording_velocities(const RecordingPaths& paths, VelocitySourceKind kind, const AdaptiveWindowParameters& estimator,
                                         std::int64_t time_offset_us) {
  if (const std::string bag = paths.motion_bag(); !bag.empty()) return bag_velocities(paths, bag, kind, estimator, time_offset_us);
  const bool joints = std::filesystem::exists(paths.joints()), imu = std::filesystem::exists(paths.imu());
  if (kind == VelocitySourceKind::automatic) {
    if (!joints && !imu) throw std::runtime_error(paths.dir + ": no joints.txt, imu.txt or gyro.txt: the robot's velocity is needed");
    kind = joints ? VelocitySourceKind::encoders : VelocitySourceKind::gyro;
  }
  if (kind == VelocitySourceKind::encoders) {
    if (!joints) throw std::runtime_error(paths.joints() + ": missing (the encoder log)");
    std::vector<JointSample> log = read_joint_log(paths.joints());
    shift(log, time_offset_us);
    return {encoder_velocities(log, estimator), "encoders"};
  }
  if (!imu) throw std::runtime_error(paths.imu() + ": missing (the IMU log)");
  std::vector<ImuSample> log = read_imu_log(paths.imu());
  shift(log, time_offset_us);
  return {gyro_velocities(log), "gyro"};
}

}  // namespace imd
