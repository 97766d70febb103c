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

namespace imd::sim {

namespace {

double uniform_in(std::mt19937_64& rng, double lo, double hi) {
  return hi > lo ? std::uniform_real_distribution<double>(lo, hi)(rng) : lo;
}
double radians(double deg) { return deg * M_PI / 180.0; }

}  // namespace

BallTrajectory::BallTrajectory(const BallParameters& b, double focal_px, double half_fov_deg, double eye_height_m,
                               const GazeFunction& gaze, double total_s, std::uint64_t seed)
    : gravity_(b.gravity_m_s2) {
  std::mt19937_64 rng(seed);
  double t = uniform_in(rng, b.gap_min_s, b.gap_max_s);
  while (t < total_s) {
    const std::array<double, 2> g = gaze(t);
    const double z = uniform_in(rng, b.depth_min_m, b.depth_max_m);
    const double direction = (rng() & 1) ? 1.0 : -1.0;
    const double speed = uniform_in(rng, b.speed_min_px_s, b.speed_max_px_s);
    // From beyond one side of the view to beyond the other (the ball's size and 10° for the
    // head's motion meanwhile), at the gaze's azimuth when the throw starts.
    const double reach = half_fov_deg + std::atan(b.radius_m / z) * 180 / M_PI + 10;
    const double x0 = z * std::tan(radians(g[0] - direction * reach)), x1 = z * std::tan(radians(g[0] + direction * reach));
    const double vx = direction * speed * z / focal_px;
    const double duration = (x1 - x0) / vx;
    // The apex half way, at an elevation drawn relative to the gaze's.
    const double apex = eye_height_m + z * std::tan(radians(g[1] + uniform_in(rng, b.apex_min_deg, b.apex_max_deg)));
    const double vy = gravity_ * duration / 2;
    const double y0 = apex - vy * vy / (2 * gravity_);
    const double spin = uniform_in(rng, -b.spin_max_deg_s, b.spin_max_deg_s);
    throws_.push_back({t, duration, Eigen::Vector3d(x0, y0, z), Eigen::Vector3d(vx, vy, 0), spin});
    t += duration + uniform_in(rng, b.gap_min_s, b.gap_max_s);
  }
}

std::optional<Eigen::Isometry3d> BallTrajectory::pose(double t) const {
  const auto it = std::upper_bound(throws_.begin(), throws_.end(), t, [](double time, const Throw& w) { return time < w.t0_s; });
  if (it == throws_.begin()) return std::nullopt;
  const Throw& w = *(it - 1);
  const double tau = t - w.t0_s;
  if (tau > w.duration_s) return std::nullopt;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translate(w.start + w.velocity * tau - Eigen::Vector3d(0, gravity_ * tau * tau / 2, 0));
  pose.rotate(Eigen::AngleAxisd(radians(w.spin_deg_s * tau), Eigen::Vector3d::UnitZ()));
  return pose;
}

SliderTrajectory::SliderTrajectory(const SliderParameters& s, const GazeFunction& gaze, double total_s, std::uint64_t seed)
    : position_(s.position), step_s_(std::max(1e-3, total_s / 1e6)) {  // 1 ms, coarser beyond 1000 s
  std::mt19937_64 rng(seed);
  const auto steps = static_cast<std::size_t>(std::ceil(total_s / step_s_)) + 2;
  offsets_.assign(steps, {0.0, 0.0});
  const double beta = 1 - s.flow_factor;
  // Moving and paused phases: it starts paused.
  std::vector<std::pair<double, bool>> phases;  // (end, moving)
  for (double t = 0, k = 0; t < total_s + 1; ++k) {
    const bool moving = static_cast<long>(k) % 2 == 1;
    t += moving ? uniform_in(rng, s.move_min_s, s.move_max_s) : uniform_in(rng, s.pause_min_s, s.pause_max_s);
    phases.emplace_back(t, moving);
  }
  std::array<double, 2> previous = gaze(0), now = {0.0, 0.0};
  std::size_t phase = 0;
  for (std::size_t k = 1; k < steps; ++k) {
    const double t = static_cast<double>(k) * step_s_;
    const std::array<double, 2> g = gaze(t);
    while (phase + 1 < phases.size() && phases[phase].first <= t - step_s_ / 2) ++phase;
    if (phases[phase].second)
      for (int a = 0; a < 2; ++a)
        now[a] = std::clamp(now[a] + beta * (g[a] - previous[a]), -s.range_deg, s.range_deg);
    offsets_[k] = now;
    previous = g;
  }
}

std::array<double, 2> SliderTrajectory::offset(double t) const {
  const double k = std::clamp(t / step_s_, 0.0, static_cast<double>(offsets_.size() - 1));
  const auto i = std::min(static_cast<std::size_t>(k), offsets_.size() - 2);
  const double f = k - static_cast<double>(i);
  const auto& a = offsets_[i];
  const auto& b = offsets_[i + 1];
  return {a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f};
}

Eigen::Isometry3d SliderTrajectory::pose(double t) const {
  const std::array<double, 2> o = offset(t);
  // Pan turns right about the vertical (the gaze's sign), tilt up about x.
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(radians(o[0]), Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-radians(o[1]), Eigen::Vector3d::UnitX())).toRotationMatrix();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = r;
  pose.translation() = r * position_;
  return pose;
}

bool SliderTrajectory::moves(double t0, double t1) const { return offset(t0) != offset(t1); }

}  // namespace imd::sim

namespace imd::sim {

RotationRig::RotationRig(const GyroRigParameters& r, const CameraPose& rest, std::uint64_t seed) : rest_(rest) {
  std::mt19937_64 rng(seed);
  const std::array<double, 3> share = {0.75, 0.5, 0.25};
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, 3> weight{};
    double sum = 0;
    for (double& w : weight) sum += w = uniform_in(rng, 0.2, 1.0);
    for (int k = 0; k < 3; ++k) {
      Wave& w = waves_[static_cast<std::size_t>(axis)][static_cast<std::size_t>(k)];
      w.frequency_hz = uniform_in(rng, 0.2, 0.8);
      // Its rate's amplitude is its share of the axis's bound.
      w.amplitude_deg = weight[static_cast<std::size_t>(k)] / sum * share[static_cast<std::size_t>(axis)] * r.max_rate_deg_s /
                        (2 * M_PI * w.frequency_hz);
      w.phase = uniform_in(rng, 0, 2 * M_PI);
    }
  }
  for (int axis = 0; axis < 3; ++axis) bias_[axis] = uniform_in(rng, -r.bias_max_deg_s, r.bias_max_deg_s);
}

double RotationRig::angle(int axis, double t) const {
  double a = 0;
  for (const Wave& w : waves_[static_cast<std::size_t>(axis)]) a += w.amplitude_deg * (std::sin(2 * M_PI * w.frequency_hz * t + w.phase) - std::sin(w.phase));
  return a;
}

double RotationRig::rate(int axis, double t) const {
  double r = 0;
  for (const Wave& w : waves_[static_cast<std::size_t>(axis)])
    r += w.amplitude_deg * 2 * M_PI * w.frequency_hz * std::cos(2 * M_PI * w.frequency_hz * t + w.phase);
  return r;
}

// R(t) = Ry(yaw) Rx(−pitch) Rz(roll) R_rest: yaw > 0 turns right, pitch > 0 looks up, roll about
// the optical axis at rest.
CameraPose RotationRig::pose(double t) const {
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd(radians(angle(0, t)), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-radians(angle(1, t)), Eigen::Vector3d::UnitX()) *
                                Eigen::AngleAxisd(radians(angle(2, t)), Eigen::Vector3d::UnitZ()))
                                   .toRotationMatrix();
  CameraPose p;
  p.rotation = turn * rest_.rotation;
  p.center = rest_.center;
  return p;
}

Eigen::Vector3d RotationRig::angular_velocity_deg_s(double t) const {
  // ω = ẏ·y + Ry (−ṗ·x) + Ry Rx (ṙ·z) in the world's axes, then in the camera's. The world's
  // axes (x right, y up, z forward) are left-handed and the camera's (x right, y down, z forward)
  // right-handed, so the sign turns: a point still in the world moves in the camera's frame as
  // −ω × p with the ω returned (a right turn, +y down, is positive).
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(radians(angle(0, t)), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(-radians(angle(1, t)), Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d world = rate(0, t) * Eigen::Vector3d::UnitY() + ry * (-rate(1, t) * Eigen::Vector3d::UnitX()) +
                                ry * rx * (rate(2, t) * Eigen::Vector3d::UnitZ());
  return -(pose(t).rotation.transpose() * world);
}

std::array<double, 2> RotationRig::gaze(double t) const { return {angle(0, t), angle(1, t)}; }

}  // namespace imd::sim

namespace imd::sim {

ArmTrajectory::ArmTrajectory(const ArmParameters& a, double total_s, std::uint64_t seed) : arm_(a) {
  std::mt19937_64 rng(seed);
  double t = uniform_in(rng, a.pause_min_s, a.pause_max_s), clock = 0;
  while (t < total_s + 1) {
    const double d = uniform_in(rng, a.move_min_s, a.move_max_s);
    moves_.push_back({t, t + d, clock});
    clock += d;
    t += d + uniform_in(rng, a.pause_min_s, a.pause_max_s);
  }
}

double ArmTrajectory::clock(double t) const {
  const auto it = std::upper_bound(moves_.begin(), moves_.end(), t, [](double time, const std::array<double, 3>& m) { return time < m[0]; });
  if (it == moves_.begin()) return 0;
  const auto& m = *(it - 1);
  return m[2] + std::min(t, m[1]) - m[0];
}

std::array<Eigen::Isometry3d, 2> ArmTrajectory::poses(double t) const {
  const double s = clock(t);
  const double shoulder = arm_.shoulder_deg + arm_.amplitude_deg * std::sin(2 * M_PI * arm_.frequency_hz * s);
  const double elbow = arm_.elbow_deg + arm_.amplitude_deg * std::sin(2 * M_PI * 1.3 * arm_.frequency_hz * s + 1.0);
  Eigen::Isometry3d upper = Eigen::Isometry3d::Identity();
  upper.translate(arm_.shoulder);
  upper.rotate(Eigen::AngleAxisd(radians(shoulder), Eigen::Vector3d::UnitZ()));
  Eigen::Isometry3d fore = upper;
  fore.translate(Eigen::Vector3d(arm_.upper_length_m, 0, -0.01));  // a little nearer: no shared faces at the elbow
  fore.rotate(Eigen::AngleAxisd(radians(elbow), Eigen::Vector3d::UnitZ()));
  return {upper, fore};
}

bool ArmTrajectory::moves(double t0, double t1) const { return clock(t0) != clock(t1); }

}  // namespace imd::sim
