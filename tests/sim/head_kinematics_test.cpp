// Image motion of static points under head rotations, against closed-form answers.

#include "sim/head_kinematics.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/pinhole_camera.hpp"

namespace imd::sim {
namespace {

const PinholeCamera kCamera = PinholeCamera::with_fov(304, 240, 60);

// d(pixel)/dt of a static world point while joint `j` turns at `rate` °/s, by central differences.
Eigen::Vector2d image_velocity(JointVector q, Joint j, double rate, const Eigen::Vector3d& point) {
  const double h = 1e-5;  // s
  JointVector a = q, b = q;
  a[j] -= rate * h;
  b[j] += rate * h;
  return (*kCamera.project(left_eye_pose(b), point) - *kCamera.project(left_eye_pose(a), point)) / (2 * h);
}

TEST(HeadKinematics, NeutralPoseLooksForwardFromAboveAndInFrontOfTheNeck) {
  const CameraPose pose = left_eye_pose({});
  EXPECT_TRUE(pose.rotation.isApprox(Eigen::Vector3d(1, -1, 1).asDiagonal().toDenseMatrix()));
  EXPECT_TRUE(pose.center.isApprox(Eigen::Vector3d(-0.034, 0.10, 0.06)));
  const auto centre = kCamera.project(pose, pose.center + Eigen::Vector3d(0, 0, 2));
  EXPECT_NEAR(centre->x(), kCamera.cx, 1e-9);
  EXPECT_NEAR(centre->y(), kCamera.cy, 1e-9);
  // Turning right (version > 0) moves the view right: a point ahead appears left of centre.
  JointVector right{};
  right[eyes_version] = 10;
  EXPECT_LT(kCamera.project(left_eye_pose(right), pose.center + Eigen::Vector3d(0, 0, 2))->x(), kCamera.cx);
  JointVector up{};
  up[neck_pitch] = 10;
  EXPECT_GT(kCamera.project(left_eye_pose(up), Eigen::Vector3d(0, 0.1, 2))->y(), kCamera.cy) << "looking up: things go down";
}

TEST(HeadKinematics, EyeVersionIsAPureRotationWithTheClosedFormFlow) {
  // A camera turning right at ω about its vertical axis sees a static point at normalised
  // (x, y) move by u' = −ω f (1 + x²), v' = −ω f x y, whatever its depth.
  JointVector q{};
  q[eyes_tilt] = 7;
  q[eyes_vergence] = 4;
  const double rate = 20;  // °/s
  const double omega = rate * M_PI / 180;
  const CameraPose pose = left_eye_pose(q);
  for (const auto& [u, v, depth] : {std::tuple{40.0, 30.0, 0.5}, std::tuple{250.0, 200.0, 3.0}, std::tuple{152.0, 120.0, 1.0},
                                    std::tuple{10.0, 220.0, 2.0}}) {
    const Eigen::Vector3d point = pose.rotation * (kCamera.ray(u, v) * depth) + pose.center;
    const double x = (u - kCamera.cx) / kCamera.fx, y = (v - kCamera.cy) / kCamera.fy;
    const Eigen::Vector2d flow = image_velocity(q, eyes_version, rate, point);
    EXPECT_NEAR(flow.x(), -omega * kCamera.fx * (1 + x * x), 1e-3) << u << "," << v;
    EXPECT_NEAR(flow.y(), -omega * kCamera.fy * x * y, 1e-3) << u << "," << v;
  }
}

TEST(HeadKinematics, NeckYawTranslatesTheEyeSoNearAndFarPointsShowParallax) {
  // Neck yaw at ω moves the camera centre C (offset from the neck axis) at ω ŷ × C; a point on
  // the optical axis at depth Z then moves by u' = −ω f (1 + C_z / Z): the difference between
  // two depths is −ω f C_z (1/Z1 − 1/Z2), zero for a pure rotation.
  const JointVector q{};
  const double rate = 10, omega = rate * M_PI / 180;
  const CameraPose pose = left_eye_pose(q);
  const double cz = pose.center.z();
  const auto flow_at = [&](double depth) {
    return image_velocity(q, neck_yaw, rate, pose.center + Eigen::Vector3d(0, 0, depth)).x();
  };
  for (const double depth : {0.4, 1.0, 2.5}) EXPECT_NEAR(flow_at(depth), -omega * kCamera.fx * (1 + cz / depth), 1e-3) << depth;
  EXPECT_NEAR(flow_at(0.4) - flow_at(2.5), -omega * kCamera.fx * cz * (1 / 0.4 - 1 / 2.5), 1e-3);
  EXPECT_GT(std::abs(flow_at(0.4) - flow_at(2.5)), 3.0) << "parallax of several px/s at 10 °/s";
  // The eyes, turning about their own centres, give no parallax at all.
  const auto eye_flow = [&](double depth) {
    return image_velocity(q, eyes_version, rate, pose.center + Eigen::Vector3d(0, 0, depth)).x();
  };
  EXPECT_NEAR(eye_flow(0.4), eye_flow(2.5), 1e-6);
}

}  // namespace
}  // namespace imd::sim
