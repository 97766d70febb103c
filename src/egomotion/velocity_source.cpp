#include "egomotion/velocity_source.hpp"

namespace imd {

std::vector<VelocitySample> encoder_velocities(const std::vector<JointSample>& joints, const AdaptiveWindowParameters& parameters) {
  std::vector<VelocitySample> out;
  if (joints.empty()) return out;
  AdaptiveWindowEstimator estimator(static_cast<int>(joints.front().q.size()), parameters);
  out.reserve(joints.size());
  for (const JointSample& j : joints) out.push_back({j.t, estimator.add(j.t, j.q)});
  return out;
}

std::vector<VelocitySample> gyro_velocities(const std::vector<ImuSample>& imu) {
  std::vector<VelocitySample> out;
  out.reserve(imu.size());
  for (const ImuSample& s : imu) out.push_back({s.t, {s.gyroscope[0], s.gyroscope[1], s.gyroscope[2]}});
  return out;
}

}  // namespace imd
