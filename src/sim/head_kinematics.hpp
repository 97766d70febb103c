#pragma once
// Forward kinematics of a humanoid head like the iCub's: six joints in degrees, and the pose of
// the left eye's camera. The eyes sit above and in front of the neck joints, so neck rotations
// also translate the camera and nearby things show parallax.
//
// World frame: x right, y up, z forward. Camera frame: x right, y down, z along the optical axis.

#include <array>

#include <Eigen/Core>

namespace imd::sim {

enum Joint : int { neck_pitch = 0, neck_roll, neck_yaw, eyes_tilt, eyes_version, eyes_vergence, joint_count };
using JointVector = std::array<double, joint_count>;  // degrees

struct HeadGeometry {
  Eigen::Vector3d neck_to_eyes{0.0, 0.10, 0.06};  // from the neck joints to the point between the eyes (m)
  double baseline = 0.068;                        // between the eyes (m)
};

struct CameraPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // camera axes in world coordinates
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // world position of the optical centre

  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const { return rotation.transpose() * (world - center); }
};

// Signs: pitch and tilt > 0 look up; yaw and version > 0 turn right; roll > 0 tilts the head to
// the right; vergence > 0 turns the eyes inwards (the left eye to the right).
CameraPose left_eye_pose(const JointVector& q, const HeadGeometry& head = {});

}  // namespace imd::sim
