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

std::vector<JointSample> read_joint_log(const std::string& path);
std::vector<ImuSample> read_imu_log(const std::string& path);
void write_joint_log(const std::string& path, const std::vector<JointSample>& samples);
void write_imu_log(const std::string& path, const std::vector<ImuSample>& samples);

}  // namespace imd
