#include "pipeline/recording_velocities.hpp"

#include <filesystem>
#include <stdexcept>

#include "io/proprioception_logs.hpp"

namespace imd {

VelocitySourceKind parse_velocity_source(const std::string& name) {
  if (name == "auto") return VelocitySourceKind::automatic;
  if (name == "encoders") return VelocitySourceKind::encoders;
  if (name == "gyro") return VelocitySourceKind::gyro;
  throw std::invalid_argument("velocity source \"" + name + "\": expected auto, encoders or gyro");
}

RecordingVelocities recording_velocities(const RecordingPaths& paths, VelocitySourceKind kind, const AdaptiveWindowParameters& estimator,
                                         std::int64_t time_offset_us) {
  const bool joints = std::filesystem::exists(paths.joints()), imu = std::filesystem::exists(paths.imu());
  if (kind == VelocitySourceKind::automatic) {
    if (!joints && !imu) throw std::runtime_error(paths.dir + ": no joints.txt, imu.txt or gyro.txt: the robot's velocity is needed");
    kind = joints ? VelocitySourceKind::encoders : VelocitySourceKind::gyro;
  }
  if (kind == VelocitySourceKind::encoders) {
    if (!joints) throw std::runtime_error(paths.joints() + ": missing (the encoder log)");
    std::vector<JointSample> joints_log = read_joint_log(paths.joints());
    for (JointSample& s : joints_log) s.t += time_offset_us;
    return {encoder_velocities(joints_log, estimator), "encoders"};
  }
  if (!imu) throw std::runtime_error(paths.imu() + ": missing (the IMU log)");
  std::vector<ImuSample> imu_log = read_imu_log(paths.imu());
  for (ImuSample& s : imu_log) s.t += time_offset_us;
  return {gyro_velocities(imu_log), "gyro"};
}

}  // namespace imd
