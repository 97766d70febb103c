#pragma once
// The simulated world at any time: where the camera is, where each moving object is (the box,
// object 1, turned by the hand) and whether it moves, each object's image bounding box, and how
// fast the surface seen at a pixel moves across the image.

#include <cstdint>
#include <array>
#include <optional>
#include <string>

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
  CameraPose pose(double t_s) const { return rig_ ? rig_->pose(t_s) : left_eye_pose(head_.joints(t_s)); }
  // The gyro rig, when the camera is on one (its true angular velocity and bias).
  const std::optional<RotationRig>& rig() const { return rig_; }
  double hand_angle(double t_s) const { return hand_.angle_deg(t_s); }
  // The gaze (pan, tilt; degrees) at t.
  std::array<double, 2> gaze(double t_s) const;
  const BallTrajectory& ball() const { return ball_; }  // its throws, when there is a ball
  // World positions of the box's eight corners at time t.
  std::array<Eigen::Vector3d, 8> object_corners(double t_s) const;

  // The moving objects, numbered 1..object_count(), made of the rigid bodies 1..body_count().
  std::size_t object_count() const { return objects_; }
  std::size_t body_count() const { return scene_.hulls.size(); }
  std::string object_name(BodyId id) const;  // "box", "ball", "slider", "arm"
  // Body `body`'s transform (its frame → world) at t, nothing while it is out of the world.
  std::optional<Eigen::Isometry3d> body_pose(BodyId body, double t_s) const;
  ObjectPoses body_poses(double t_s) const;  // every body's
  // Whether object `id` moves between t0 and t1 (its events are independent motion then).
  bool object_moves(BodyId id, double t0_s, double t1_s) const;

  // The largest image displacement between t0 and t1 of probe points: rays through the image
  // corners and centre at the nearest and farthest depths (camera motion), and the objects'
  // hulls (the box's always, the others' while near the sensor).
  double max_displacement(double t0_s, double t1_s) const;
  // Object `id`'s bounding box in the image, if all of its hull is in front of the camera and
  // some of the box on the sensor.
  std::optional<RegionOfInterest> object_box(BodyId id, double t_s) const;
  std::optional<RegionOfInterest> roi(double t_s) const { return object_box(1, t_s); }  // the box's
  // Image velocity (px/s) of the surface point seen at a pixel's centre in `frame` (rendered at
  // t0 with pose p0), followed to t1.
  ImageVelocity velocity(const RenderedFrame& frame, std::size_t pixel, double t0_s, double t1_s, const CameraPose& p0,
                         const CameraPose& p1) const;

 private:
  enum class Kind { box, ball, slider, arm_upper, arm_fore };
  BodyId first_body(BodyId object) const;
  Scene scene_;
  PinholeCamera camera_;
  HeadTrajectory head_;
  HandTrajectory hand_;
  std::optional<RotationRig> rig_;
  std::vector<Kind> kinds_;  // per body, element k − 1 for body k
  std::size_t objects_ = 0;
  BallTrajectory ball_;
  SliderTrajectory slider_;
  ArmTrajectory arm_;
};

}  // namespace imd::sim
