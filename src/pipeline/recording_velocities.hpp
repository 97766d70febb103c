#pragma once
// A recording's velocity source: the joint encoders (joints.txt, or a bag's sensor_msgs/JointState
// topic, differentiated) or the IMU's gyroscope (imu.txt, or a bag's sensor_msgs/Imu topic),
// chosen by name or by what the recording has.

#include <cstdint>
#include <string>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "io/recording.hpp"

namespace imd {

// Where a recording's velocities come from: the encoders, the gyroscope, or automatic (encoders if present).
enum class VelocitySourceKind { automatic, encoders, gyro };

VelocitySourceKind parse_velocity_source(const std::string& name);  // "auto", "encoders", "gyro"

// A recording's velocity samples and their source.
struct RecordingVelocities {
  std::vector<VelocitySample> samples;  // in time order
  std::string source;  // "encoders" or "gyro"
};

// Throws std::runtime_error naming the file when the chosen (or any, for automatic) log is missing.
// time_offset_us moves the log onto the events' clock: log time + time_offset_us = event time
// (what `imd align` measures; 0 for a log already on the events' clock).
RecordingVelocities recording_velocities(const RecordingPaths& paths, VelocitySourceKind kind, const AdaptiveWindowParameters& estimator,
                                         std::int64_t time_offset_us = 0);

}  // namespace imd
