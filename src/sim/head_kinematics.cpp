#include "sim/head_kinematics.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace imd::sim {

namespace {
double radians(double degrees) { return degrees * M_PI / 180.0; }
}  // namespace

CameraPose left_eye_pose(const JointVector& q, const HeadGeometry& head) {
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  // The chain from the torso: neck pitch, then roll, then yaw; the eyes' tilt, then pan.
  const Eigen::Matrix3d neck = (AngleAxisd(-radians(q[neck_pitch]), Vector3d::UnitX()) *
                                AngleAxisd(-radians(q[neck_roll]), Vector3d::UnitZ()) *
                                AngleAxisd(radians(q[neck_yaw]), Vector3d::UnitY()))
                                   .toRotationMatrix();
  const double pan = q[eyes_version] + q[eyes_vergence] / 2.0;  // the left eye
  const Eigen::Matrix3d eye =
      (AngleAxisd(-radians(q[eyes_tilt]), Vector3d::UnitX()) * AngleAxisd(radians(pan), Vector3d::UnitY())).toRotationMatrix();
  const Eigen::Matrix3d y_down = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  CameraPose pose;
  pose.rotation = neck * eye * y_down;
  pose.center = neck * (head.neck_to_eyes + Vector3d(-head.baseline / 2.0, 0.0, 0.0));
  return pose;
}

}  // namespace imd::sim
