#pragma once
// A recording's velocity source: the joint encoders (joints.txt, differentiated) or the IMU's
// gyroscope (imu.txt), chosen by name or by what the folder has.

#include <string>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "io/recording.hpp"

namespace imd {

// Where a recording's velocities come from: joints.txt, imu.txt, or automatic (encoders if present).
enum class VelocitySourceKind { automatic, encoders, gyro };

VelocitySourceKind parse_velocity_source(const std::string& name);  // "auto", "encoders", "gyro"

// A recording's velocity samples and their source.
struct RecordingVelocities {
  std::vector<VelocitySample> samples;  // in time order
  std::string source;  // "encoders" or "gyro"
};

// Throws std::runtime_error naming the file when the chosen (or any, for automatic) log is missing.
RecordingVelocities recording_velocities(const RecordingPaths& paths, VelocitySourceKind kind, const AdaptiveWindowParameters& estimator);

}  // namespace imd
