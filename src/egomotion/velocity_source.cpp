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

std::vector<VelocitySample> central_difference_velocities(const std::vector<JointSample>& joints) {
  std::vector<VelocitySample> out;
  out.reserve(joints.size());
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const JointSample& a = joints[k > 0 ? k - 1 : k];
    const JointSample& b = joints[k + 1 < joints.size() ? k + 1 : k];
    VelocitySample s{joints[k].t, std::vector<double>(joints[k].q.size(), 0.0)};
    if (b.t > a.t)
      for (std::size_t j = 0; j < s.v.size(); ++j) s.v[j] = (b.q[j] - a.q[j]) * 1e6 / static_cast<double>(b.t - a.t);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<VelocitySample> gyro_velocities(const std::vector<ImuSample>& imu) {
  std::vector<VelocitySample> out;
  out.reserve(imu.size());
  for (const ImuSample& s : imu) out.push_back({s.t, {s.gyroscope[0], s.gyroscope[1], s.gyroscope[2]}});
  return out;
}

}  // namespace imd
