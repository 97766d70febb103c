#pragma once
// Text logs of the robot's motion sensors, '#' comments allowed:
//   joint encoders: `t_us q0 ... qN` (degrees; the same N on every line)
//   IMU:            `t_us gx gy gz` (°/s), or the full `t_us temp ax ay az gx gy gz mx my mz`
//                   (what imd writes from AEDAT 4), or `t_unix_us t_us gx gy gz` (a gyro logged
//                   on two clocks, the second the events' clock)
// Small files by nature (100 Hz–1 kHz), so they are read whole.

#include <string>
#include <vector>

#include "events/proprioception.hpp"

namespace imd {

// Throws FormatError naming the file and line (a field that is not a number, a NaN or an infinity).
std::vector<JointSample> read_joint_log(const std::string& path);
// Any of the IMU layouts above; throws FormatError naming the file and line.
std::vector<ImuSample> read_imu_log(const std::string& path);
// `t_us q0 ... qN` per line, written whole or not at all.
void write_joint_log(const std::string& path, const std::vector<JointSample>& samples);
// The full layout per line, written whole or not at all.
void write_imu_log(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace imd
