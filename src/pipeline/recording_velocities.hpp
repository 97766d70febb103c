#pragma once
// A recording's velocity source: the joint encoders (joints.txt, differentiated) or the IMU's
// gyroscope (imu.txt), chosen by name or by what the folder has.

#include <string>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "io/recording.hpp"

namespace imd {

enum class VelocitySourceKind { automatic, encoders, gyro };

VelocitySourceKind parse_velocity_source(const std::string& name);  // "auto", "encoders", "gyro"

struct RecordingVelocities {
  std::vector<VelocitySample> samples;
  std::string source;  // "encoders" or "gyro"
};

// Throws std::runtime_error naming the file when the chosen (or any, for automatic) log is missing.
RecordingVelocities recording_velocities(const RecordingPaths& paths, VelocitySourceKind kind, const AdaptiveWindowParameters& estimator);

}  // namespace imd
