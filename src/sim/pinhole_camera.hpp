#pragma once
// Pinhole intrinsics of the simulated sensor (no distortion).

#include <cmath>
#include <optional>

#include <Eigen/Core>

#include "sim/head_kinematics.hpp"

namespace imd::sim {

struct PinholeCamera {
  int width = 304;
  int height = 240;
  double fx = 0, fy = 0, cx = 0, cy = 0;

  // Square pixels, principal point at the centre, the given horizontal field of view.
  static PinholeCamera with_fov(int width, int height, double horizontal_fov_deg) {
    PinholeCamera c;
    c.width = width;
    c.height = height;
    c.fx = c.fy = (width / 2.0) / std::tan(horizontal_fov_deg * M_PI / 360.0);
    c.cx = width / 2.0;
    c.cy = height / 2.0;
    return c;
  }

  // Pixel coordinates (x right, y down; pixel (i, j) covers [i, i+1) x [j, j+1)) of a point in
  // camera coordinates, if it is in front of the camera.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const {
    if (p_camera.z() <= 1e-6) return std::nullopt;
    return Eigen::Vector2d(fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy);
  }
  std::optional<Eigen::Vector2d> project(const CameraPose& pose, const Eigen::Vector3d& p_world) const {
    return project(pose.to_camera(p_world));
  }
  // Direction (camera frame, z = 1) of the ray through image point (u, v).
  Eigen::Vector3d ray(double u, double v) const { return {(u - cx) / fx, (v - cy) / fy, 1.0}; }
};

}  // namespace imd::sim
