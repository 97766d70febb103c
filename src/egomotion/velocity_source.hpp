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

struct VelocitySample {
  std::int64_t t = 0;     // µs, the events' clock
  std::vector<double> v;  // °/s per joint, or per gyro axis
};

std::vector<VelocitySample> encoder_velocities(const std::vector<JointSample>& joints, const AdaptiveWindowParameters& parameters);
std::vector<VelocitySample> gyro_velocities(const std::vector<ImuSample>& imu);

// Steps through a velocity series in time: the latest sample at or before each time asked for.
class VelocityTimeline {
 public:
  explicit VelocityTimeline(const std::vector<VelocitySample>& samples) : samples_(samples) {}
  // nullptr before the first sample; times must not go back.
  const VelocitySample* at(std::int64_t t);

 private:
  const std::vector<VelocitySample>& samples_;
  std::size_t next_ = 0;
};

}  // namespace imd
