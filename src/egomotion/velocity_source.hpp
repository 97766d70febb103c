#pragma once
// The robot's velocity over time, whatever measures it: joint encoders differentiated by the
// adaptive-window estimator, or an IMU's gyroscope read as it is. Learning and classification
// take either; only the number of dimensions differs.

#include <cstdint>
#include <string>
#include <vector>

#include "egomotion/adaptive_window_estimator.hpp"
#include "events/proprioception.hpp"

namespace imd {

// The robot's velocity at one time: the ego-motion model's input.
struct VelocitySample {
  std::int64_t t = 0;     // µs, the events' clock
  std::vector<double> v;  // °/s per joint, or per gyro axis
};

// Joint velocities from encoder positions, by the adaptive-window estimator, one per sample.
std::vector<VelocitySample> encoder_velocities(const std::vector<JointSample>& joints, const AdaptiveWindowParameters& parameters);
// Joint velocities by central differences, (q[k+1] − q[k−1]) / (t[k+1] − t[k−1]) at t[k] (one-sided
// at the ends): noisier than the estimator above but without its lag, which is what aligning a
// log's clock with the events' needs (ClockOffsetEstimator).
std::vector<VelocitySample> central_difference_velocities(const std::vector<JointSample>& joints);
// The gyroscope's angular velocities as they are, one per sample.
std::vector<VelocitySample> gyro_velocities(const std::vector<ImuSample>& imu);

}  // namespace imd
