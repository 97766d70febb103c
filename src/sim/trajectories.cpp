#include "sim/trajectories.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace imd::sim {

namespace {

double minimum_jerk(double tau) { return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau); }

template <typename Segment>
const Segment& segment_at(const std::vector<Segment>& segments, double t) {
  const auto it = std::upper_bound(segments.begin(), segments.end(), t,
                                   [](double time, const Segment& s) { return time < s.t0_s; });
  return it == segments.begin() ? segments.front() : *(it - 1);
}

}  // namespace

HeadTrajectory HeadTrajectory::point_to_point(const GazeTargets& g, const std::vector<double>& durations, double fixation,
                                              double total, std::uint64_t seed) {
  if (durations.empty()) throw std::invalid_argument("point-to-point gaze needs at least one movement duration");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pan(-g.pan_range, g.pan_range), tilt(-g.tilt_range, g.tilt_range);
  HeadTrajectory h;
  h.targets_ = g;
  double t = 0, p = 0, q = 0;
  for (std::size_t k = 0; t < total; ++k) {
    const double d = durations[k % durations.size()];
    const double p1 = pan(rng), q1 = tilt(rng);
    h.segments_.push_back({t, d, p, q, p1, q1, true});
    t += d;
    h.segments_.push_back({t, fixation, p1, q1, p1, q1, true});
    t += fixation;
    p = p1, q = q1;
  }
  return h;
}

HeadTrajectory HeadTrajectory::constant_speed(const GazeTargets& g, double speed, double total, std::uint64_t seed) {
  if (!(speed > 0)) throw std::invalid_argument("head speed must be positive");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pan(-g.pan_range, g.pan_range), tilt(-g.tilt_range, g.tilt_range);
  HeadTrajectory h;
  h.targets_ = g;
  double t = 0, p = 0, q = 0;
  while (t < total) {
    const double p1 = pan(rng), q1 = tilt(rng);
    const double d = std::hypot(p1 - p, q1 - q) / speed;
    if (d < 1e-3) continue;
    h.segments_.push_back({t, d, p, q, p1, q1, false});
    t += d;
    p = p1, q = q1;
  }
  return h;
}

HeadTrajectory HeadTrajectory::still(const GazeTargets& g, double total) {
  HeadTrajectory h;
  h.targets_ = g;
  h.segments_.push_back({0, total, 0, 0, 0, 0, false});
  return h;
}

JointVector HeadTrajectory::joints(double t) const {
  const GazeSegment& s = segment_at(segments_, t);
  const double tau = std::clamp((t - s.t0_s) / s.duration_s, 0.0, 1.0);
  const double f = s.minimum_jerk ? minimum_jerk(tau) : tau;
  const double pan = s.pan0 + (s.pan1 - s.pan0) * f, tilt = s.tilt0 + (s.tilt1 - s.tilt0) * f;
  JointVector q{};
  q[neck_pitch] = targets_.neck_share * tilt;
  q[neck_yaw] = targets_.neck_share * pan;
  q[eyes_tilt] = (1 - targets_.neck_share) * tilt;
  q[eyes_version] = (1 - targets_.neck_share) * pan;
  q[eyes_vergence] = targets_.vergence;
  return q;
}

HandTrajectory::HandTrajectory(const HandMotion& m, double total, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> pause(m.pause_min_s, std::max(m.pause_min_s, m.pause_max_s));
  if (!(m.speed_deg_s > 0)) {
    segments_.push_back({0, total, 0, 0});
    return;
  }
  // Start at rest in the middle, turn to one end, then back and forth.
  double t = pause(rng), angle = 0, target = m.amplitude_deg;
  segments_.push_back({0, t, 0, 0});
  while (t < total) {
    const double d = std::abs(target - angle) / m.speed_deg_s;
    segments_.push_back({t, d, angle, target});
    t += d;
    const double rest = pause(rng);
    segments_.push_back({t, rest, target, target});
    t += rest;
    angle = target;
    target = -target;
  }
}

const HandTrajectory::Segment& HandTrajectory::at(double t) const { return segment_at(segments_, t); }

double HandTrajectory::angle_deg(double t) const {
  const Segment& s = at(t);
  if (s.duration_s <= 0) return s.angle1;
  return s.angle0 + (s.angle1 - s.angle0) * std::clamp((t - s.t0_s) / s.duration_s, 0.0, 1.0);
}

}  // namespace imd::sim
