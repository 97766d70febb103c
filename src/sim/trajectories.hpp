#pragma once
// How the head and the hand move over time.
//
// The head moves its gaze, (pan, tilt) in degrees, shared between neck and eyes as a gaze
// controller does: point-to-point movements with minimum-jerk profiles, or constant-speed sweeps.
// The hand turns the box back and forth about the wrist's vertical axis, pausing at each end.

#include <cstdint>
#include <vector>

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
