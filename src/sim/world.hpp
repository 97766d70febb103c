#pragma once
// The simulated world at any time: where the camera is, how the box is turned, what the box's
// image bounding box is, and how fast the surface seen at a pixel moves across the image.

#include <cstdint>
#include <optional>

#include "events/ground_truth.hpp"
#include "sim/head_kinematics.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/renderer.hpp"
#include "sim/scene.hpp"
#include "sim/simulation_config.hpp"
#include "sim/trajectories.hpp"

namespace imd::sim {

// Sub-seeds of the one seed, so that changing one part (say noise) leaves the others alike.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t part);

class World {
 public:
  explicit World(const SimulationConfig& config);

  const Scene& scene() const { return scene_; }
  const PinholeCamera& camera() const { return camera_; }
  JointVector joints(double t_s) const { return head_.joints(t_s); }
  CameraPose pose(double t_s) const { return left_eye_pose(head_.joints(t_s)); }
  double hand_angle(double t_s) const { return hand_.angle_deg(t_s); }
  // World positions of the box's eight corners at time t.
  std::array<Eigen::Vector3d, 8> object_corners(double t_s) const;

  // The largest image displacement between t0 and t1 of probe points: rays through the image
  // corners and centre at the nearest and farthest depths (camera motion), and the box's corners.
  double max_displacement(double t0_s, double t1_s) const;
  // The box's bounding box in the image, if all of it is in front of the camera and some on the sensor.
  std::optional<RegionOfInterest> roi(double t_s) const;
  // Image velocity (px/s) of the surface point seen at a pixel's centre in `frame` (rendered at
  // t0 with pose p0), followed to t1.
  ImageVelocity velocity(const RenderedFrame& frame, std::size_t pixel, double t0_s, double t1_s, const CameraPose& p0,
                         const CameraPose& p1) const;

 private:
  Scene scene_;
  PinholeCamera camera_;
  HeadTrajectory head_;
  HandTrajectory hand_;
};

}  // namespace imd::sim
