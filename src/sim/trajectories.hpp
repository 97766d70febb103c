#pragma once
// How the head and the hand move over time.
//
// The head moves its gaze, (pan, tilt) in degrees, shared between neck and eyes as a gaze
// controller does: point-to-point movements with minimum-jerk profiles, or constant-speed sweeps.
// The hand turns the box back and forth about the wrist's vertical axis, pausing at each end.
// A ball is thrown across the view; a box slides with the background's flow.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/head_kinematics.hpp"

namespace imd::sim {

struct GazeSegment {
  double t0_s, duration_s;
  double pan0, tilt0, pan1, tilt1;  // degrees
  bool minimum_jerk;                // else constant speed
};

struct GazeTargets {
  double pan_range = 15.0;    // targets uniformly within ±pan_range, ±tilt_range (degrees)
  double tilt_range = 10.0;
  double neck_share = 0.5;    // fraction of the gaze taken by the neck, the rest by the eyes
  double vergence = 4.0;      // degrees: fixating about 1 m away
};

class HeadTrajectory {
 public:
  // Minimum-jerk movements between random targets, durations cycling through `durations_s`,
  // each followed by a fixation of `fixation_s`.
  static HeadTrajectory point_to_point(const GazeTargets& targets, const std::vector<double>& durations_s,
                                       double fixation_s, double total_s, std::uint64_t seed);
  // Straight sweeps between random targets at a constant gaze speed (°/s), without pauses.
  static HeadTrajectory constant_speed(const GazeTargets& targets, double speed_deg_s, double total_s,
                                       std::uint64_t seed);
  // A head that never moves (gaze straight ahead).
  static HeadTrajectory still(const GazeTargets& targets, double total_s);

  JointVector joints(double t_s) const;

 private:
  GazeTargets targets_;
  std::vector<GazeSegment> segments_;
};

struct HandMotion {
  double speed_deg_s = 0;        // 0: the box stands still
  double amplitude_deg = 45;     // it turns between −amplitude and +amplitude
  double pause_min_s = 0.3;      // pauses at the ends, uniformly between min and max
  double pause_max_s = 1.0;
};

class HandTrajectory {
 public:
  HandTrajectory(const HandMotion& motion, double total_s, std::uint64_t seed);
  double angle_deg(double t_s) const;

 private:
  struct Segment {
    double t0_s, duration_s, angle0, angle1;
  };
  const Segment& at(double t_s) const;
  std::vector<Segment> segments_;
};

}  // namespace imd::sim

namespace imd::sim {

// Where the camera looks at time t: gaze (pan, tilt) in degrees, pan > 0 right, tilt > 0 up.
using GazeFunction = std::function<std::array<double, 2>(double t_s)>;

// A small textured ball (a disc facing the camera, spinning about its axis) thrown across the
// view again and again: each throw flies at one depth straight across, from beyond one side of
// the view to beyond the other, on a parabola whose apex is near the middle of the view, at a
// horizontal image speed drawn from a range; between throws it is out of the world.
struct BallParameters {
  bool enabled = false;
  double radius_m = 0.05;
  double depth_min_m = 0.6, depth_max_m = 1.4;          // world z of a throw
  double speed_min_px_s = 400, speed_max_px_s = 700;    // horizontal image speed of a throw
  double gap_min_s = 1.0, gap_max_s = 2.5;              // between throws
  double apex_min_deg = -5, apex_max_deg = 12;          // the apex's elevation from the gaze's
  double spin_max_deg_s = 360;                          // spin about its axis, up to this either way
  double gravity_m_s2 = 9.81;
};

class BallTrajectory {
 public:
  BallTrajectory() = default;
  // `focal_px` converts image speeds to world speeds at a throw's depth; `half_fov_deg` and the
  // gaze at a throw's start put its ends beyond the view; `eye_height_m` is the camera's height.
  BallTrajectory(const BallParameters& ball, double focal_px, double half_fov_deg, double eye_height_m, const GazeFunction& gaze,
                 double total_s, std::uint64_t seed);
  // The ball's transform (its disc's frame → world) at t, nothing between throws.
  std::optional<Eigen::Isometry3d> pose(double t_s) const;

  struct Throw {
    double t0_s, duration_s;
    Eigen::Vector3d start;     // world position at t0
    Eigen::Vector3d velocity;  // at t0 (m/s)
    double spin_deg_s;
  };
  const std::vector<Throw>& throws() const { return throws_; }

 private:
  std::vector<Throw> throws_;
  double gravity_ = 9.81;
};

// A box moving with the background's flow: while it moves it turns about the neck by
// (1 − flow_factor) times the gaze's change, so its image moves flow_factor times as fast as the
// background's, the same way (1 would be the room, 0 a box carried by the head); it pauses
// between moves and stops at the ends of its rail (±range_deg about the neck).
struct SliderParameters {
  bool enabled = false;
  Eigen::Vector3d position{-0.2, 0.0, 0.9};  // its centre at rest (world, m)
  Eigen::Vector3d size{0.14, 0.10, 0.04};    // width, height, depth (m)
  double flow_factor = 2.0;
  double range_deg = 20;
  double move_min_s = 1.0, move_max_s = 3.0;
  double pause_min_s = 0.5, pause_max_s = 1.5;
};

class SliderTrajectory {
 public:
  SliderTrajectory() = default;
  SliderTrajectory(const SliderParameters& slider, const GazeFunction& gaze, double total_s, std::uint64_t seed);
  Eigen::Isometry3d pose(double t_s) const;  // its box's frame (centred) → world
  bool moves(double t0_s, double t1_s) const;

 private:
  std::array<double, 2> offset(double t_s) const;  // (pan, tilt) about the neck, degrees
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  double step_s_ = 1e-3;
  std::vector<std::array<double, 2>> offsets_;  // every step_s_ (1 ms up to 1000 s)
};

}  // namespace imd::sim

namespace imd::sim {

// A camera held in the hand (or on a drone) turning freely about its optical centre instead of
// the head: yaw, pitch and roll each a sum of three slow sine waves (0.2-0.8 Hz) whose rates
// add up to at most 75, 50 and 25 % of max_rate_deg_s, so the angular velocity is smooth, random
// and never above 0.94 x max_rate_deg_s. Its gyroscope reads the angular velocity in the camera
// frame (x right, y down, z forward) plus a constant bias per axis and white noise.
struct GyroRigParameters {
  double max_rate_deg_s = 60;
  double rate_hz = 1000;        // imu.txt's sample rate
  double noise_deg_s = 0.1;     // white noise of a sample (standard deviation)
  double bias_max_deg_s = 0.5;  // each axis's bias, uniform within ±this
};

class RotationRig {
 public:
  RotationRig(const GyroRigParameters& rig, const CameraPose& rest, std::uint64_t seed);
  CameraPose pose(double t_s) const;
  Eigen::Vector3d angular_velocity_deg_s(double t_s) const;  // in the camera frame
  std::array<double, 2> gaze(double t_s) const;              // (yaw, pitch), degrees
  const Eigen::Vector3d& bias_deg_s() const { return bias_; }

 private:
  struct Wave {
    double amplitude_deg, frequency_hz, phase;
  };
  double angle(int axis, double t_s) const;  // degrees
  double rate(int axis, double t_s) const;   // °/s
  std::array<std::array<Wave, 3>, 3> waves_{};  // yaw, pitch, roll
  CameraPose rest_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
};

}  // namespace imd::sim

namespace imd::sim {

// A two-link arm waving in a plane facing the camera: the upper arm turns about the forward
// axis through the shoulder, the forearm about the elbow; each joint swings sinusoidally about
// its mean angle while the arm moves (the elbow 1.3 times as fast), and holds still in pauses.
struct ArmParameters {
  bool enabled = false;
  Eigen::Vector3d shoulder{0.18, 0.32, 0.9};  // world (m)
  double upper_length_m = 0.22, fore_length_m = 0.18;
  double width_m = 0.05, thickness_m = 0.04;
  double shoulder_deg = -150;  // the upper arm's mean angle from +x (right), counter-clockwise as seen
  double elbow_deg = 50;       // the forearm's mean angle to the upper arm
  double amplitude_deg = 30;   // each joint's swing about its mean
  double frequency_hz = 0.4;   // the shoulder's
  double move_min_s = 1.0, move_max_s = 3.0;
  double pause_min_s = 0.5, pause_max_s = 1.5;
};

class ArmTrajectory {
 public:
  ArmTrajectory() = default;
  ArmTrajectory(const ArmParameters& arm, double total_s, std::uint64_t seed);
  // The links' frames (each reaching along its +x) → world: the upper arm, the forearm.
  std::array<Eigen::Isometry3d, 2> poses(double t_s) const;
  bool moves(double t0_s, double t1_s) const;

 private:
  double clock(double t_s) const;  // seconds of motion before t
  ArmParameters arm_;
  std::vector<std::array<double, 3>> moves_;  // (start, end, clock at start) of each move
};

}  // namespace imd::sim
