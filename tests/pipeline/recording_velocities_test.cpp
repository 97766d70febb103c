// A recording's velocity source: encoders when it has them, else the gyroscope, and a clear
// error when it has neither or lacks the one asked for.

#include "pipeline/recording_velocities.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "io/proprioception_logs.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(RecordingVelocities, TheGyroPlugsInWhereThereAreNoEncoders) {
  test::TempDir dir;
  const RecordingPaths paths{dir.file("rec")};
  std::filesystem::create_directories(paths.dir);
  std::vector<ImuSample> imu(50);
  for (std::size_t i = 0; i < imu.size(); ++i) {
    imu[i].t = static_cast<std::int64_t>(i) * 1000;
    imu[i].gyroscope = {static_cast<float>(i), -2.5f, 0.25f};
  }
  write_imu_log(paths.imu(), imu);
  const RecordingVelocities v = recording_velocities(paths, VelocitySourceKind::automatic, AdaptiveWindowParameters{});
  EXPECT_EQ(v.source, "gyro");
  ASSERT_EQ(v.samples.size(), imu.size());
  EXPECT_EQ(v.samples[7].t, 7000);
  EXPECT_EQ(v.samples[7].v, (std::vector<double>{7.0, -2.5, 0.25}));
  try {
    recording_velocities(paths, VelocitySourceKind::encoders, AdaptiveWindowParameters{});
    ADD_FAILURE() << "no encoder log, yet no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joints.txt"), std::string::npos) << e.what();
  }
  // With encoders too, automatic takes them: a ramp of 2°/s on every joint.
  std::vector<JointSample> joints;
  for (int k = 0; k < 30; ++k) joints.push_back({k * 10000, std::vector<double>(6, 0.02 * k)});
  write_joint_log(paths.joints(), joints);
  const RecordingVelocities e = recording_velocities(paths, VelocitySourceKind::automatic, AdaptiveWindowParameters{});
  EXPECT_EQ(e.source, "encoders");
  EXPECT_NEAR(e.samples.back().v[3], 2.0, 1e-6);
  EXPECT_THROW(parse_velocity_source("odometry"), std::invalid_argument);
}

}  // namespace
}  // namespace imd
