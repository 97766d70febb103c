#include "io/proprioception_logs.hpp"

#include <gtest/gtest.h>

#include "io/aedat4_format.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

TEST(ProprioceptionLogs, JointLogReadsEveryJoint) {
  test::TempDir dir;
  const std::string path = dir.file("joints.txt");
  test::write_bytes(path, "# t_us q0..q5 (deg)\n0 0 0 0 0 0 0\n10000 1.5 -2 3 4 5e-1 6\n");
  const auto joints = read_joint_log(path);
  ASSERT_EQ(joints.size(), 2u);
  EXPECT_EQ(joints[1].t, 10000);
  EXPECT_EQ(joints[1].q, (std::vector<double>{1.5, -2, 3, 4, 0.5, 6}));
}

TEST(ProprioceptionLogs, JointLogErrorsNameTheLine) {
  test::TempDir dir;
  const std::string path = dir.file("joints.txt");
  const std::pair<const char*, const char*> cases[] = {
      {"0 1 2 3\n10 1 2\n", ": line 2: has 2 joints, earlier lines 3"},
      {"0 1 2\n10 1 x\n", ": line 2: field 3 \"x\" is not a number"},
      {"10 1 2\n5 1 2\n", ": line 2: time goes back from 10 to 5 us"},
      {"0 1 2\n10 1 2\n10 1 3\n", ": line 3: time 10 us repeats the previous sample's"},
      {"1.5 1 2\n", ": line 1: time \"1.5\" is not integer microseconds"},
      {"# nothing\n", ": no joint samples"},
  };
  for (const auto& [text, message] : cases) {
    test::write_bytes(path, text);
    test::expect_format_error([&] { read_joint_log(path); }, path + message);
  }
}

TEST(ProprioceptionLogs, ImuLogTakesItsThreeLayouts) {
  test::TempDir dir;
  const std::string path = dir.file("imu.txt");
  test::write_bytes(path, "100 1 2 3\n200 4 5 6\n");
  auto imu = read_imu_log(path);
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[1].t, 200);
  EXPECT_EQ(imu[1].gyroscope, (std::array<float, 3>{4, 5, 6}));
  test::write_bytes(path, "1688649906029896 4479009 -0.595093 15.380858 1.464844\n");
  imu = read_imu_log(path);
  EXPECT_EQ(imu[0].t, 4479009) << "the second clock is the events'";
  EXPECT_FLOAT_EQ(imu[0].gyroscope[1], 15.380858f);
  test::write_bytes(path, "5 27.75 -0.06 -0.99 -0.097 6.45 2.57 -0.16 0 0 0\n");
  imu = read_imu_log(path);
  EXPECT_FLOAT_EQ(imu[0].temperature, 27.75f);
  EXPECT_FLOAT_EQ(imu[0].accelerometer[1], -0.99f);
  EXPECT_FLOAT_EQ(imu[0].gyroscope[2], -0.16f);
  test::write_bytes(path, "5 1 2\n");
  EXPECT_THROW(read_imu_log(path), FormatError);
}

TEST(ProprioceptionLogs, RealGyroLogAndAedat4ImuRoundTrip) {
  IMD_REQUIRE_DATA();
  const auto gyro = read_imu_log(test::data_file("jstr_davis346_rotation_ball/gyro.txt"));
  EXPECT_EQ(gyro.size(), 480u);
  EXPECT_EQ(gyro.front().t, 4479009);
  EXPECT_FLOAT_EQ(gyro.front().gyroscope[1], 15.380858f);
  const auto imu = read_aedat4_imu(test::data_file("aedat4_davis346_handheld/davis.aedat4"));
  test::TempDir dir;
  write_imu_log(dir.file("imu.txt"), imu);
  const auto back = read_imu_log(dir.file("imu.txt"));
  ASSERT_EQ(back.size(), imu.size());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(back[i].t, imu[i].t);
    EXPECT_EQ(back[i].gyroscope, imu[i].gyroscope) << "%.9g keeps every float";
    EXPECT_EQ(back[i].accelerometer, imu[i].accelerometer);
  }
}

}  // namespace
}  // namespace imd
