#include "sim/world.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

namespace imd::sim {

std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t part) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(part)};
  std::array<std::uint32_t, 2> out;
  s.generate(out.begin(), out.end());
  return (std::uint64_t{out[0]} << 32) | out[1];
}

namespace {

HeadTrajectory make_head(const SimulationConfig& c) {
  const std::uint64_t seed = derive_seed(c.seed, 2);
  switch (c.head_mode) {
    case HeadMode::point_to_point:
      return HeadTrajectory::point_to_point(c.gaze, c.movement_durations_s, c.fixation_s, c.duration_s, seed);
    case HeadMode::constant_speed: return HeadTrajectory::constant_speed(c.gaze, c.head_speed_deg_s, c.duration_s, seed);
    case HeadMode::still: break;
  }
  return HeadTrajectory::still(c.gaze, c.duration_s);
}

// The scene's moving objects beside the box, from the config.
ExtraObjects extra_objects(const SimulationConfig& c) {
  ExtraObjects e;
  if (c.ball.enabled) e.ball_radius_m = c.ball.radius_m;
  if (c.slider.enabled) e.slider_size_m = c.slider.size;
  if (c.arm.enabled) {
    e.arm_upper_size_m = {c.arm.upper_length_m, c.arm.width_m, c.arm.thickness_m};
    e.arm_fore_size_m = {c.arm.fore_length_m, c.arm.width_m, c.arm.thickness_m};
  }
  return e;
}

}  // namespace

World::World(const SimulationConfig& c)
    : scene_(make_scene(c.scene, c.hand, derive_seed(c.seed, 1), extra_objects(c))),
      camera_(PinholeCamera::with_fov(c.width, c.height, c.fov_deg)), head_(make_head(c)),
      hand_(c.hand_motion, c.duration_s, derive_seed(c.seed, 3)) {
  if (c.rig == RigMode::gyro) {
    // At the head's resting left eye, looking straight ahead.
    JointVector rest{};
    rig_.emplace(c.gyro, left_eye_pose(rest), derive_seed(c.seed, 8));
  }
  kinds_.push_back(Kind::box);
  const GazeFunction look = [this](double t) { return gaze(t); };
  if (c.ball.enabled) {
    kinds_.push_back(Kind::ball);
    ball_ = BallTrajectory(c.ball, camera_.fx, c.fov_deg / 2, pose(0).center.y(), look, c.duration_s, derive_seed(c.seed, 6));
  }
  if (c.slider.enabled) {
    kinds_.push_back(Kind::slider);
    slider_ = SliderTrajectory(c.slider, look, c.duration_s, derive_seed(c.seed, 7));
  }
  if (c.arm.enabled) {
    kinds_.push_back(Kind::arm_upper);
    kinds_.push_back(Kind::arm_fore);
    arm_ = ArmTrajectory(c.arm, c.duration_s, derive_seed(c.seed, 10));
  }
  for (std::size_t b = 1; b <= body_count(); ++b) objects_ = std::max<std::size_t>(objects_, scene_.object_of(static_cast<BodyId>(b)));
}

BodyId World::first_body(BodyId object) const {
  for (std::size_t b = 1; b <= body_count(); ++b)
    if (scene_.object_of(static_cast<BodyId>(b)) == object) return static_cast<BodyId>(b);
  return kBackground;
}

std::array<double, 2> World::gaze(double t) const {
  if (rig_) return rig_->gaze(t);
  const JointVector q = head_.joints(t);
  return {q[neck_yaw] + q[eyes_version], q[neck_pitch] + q[eyes_tilt]};
}

std::array<Eigen::Vector3d, 8> World::object_corners(double t) const {
  const Eigen::Isometry3d o = scene_.object_transform(hand_angle(t));
  std::array<Eigen::Vector3d, 8> corners;
  for (std::size_t k = 0; k < 8; ++k) corners[k] = o * scene_.hulls.front()[k];
  return corners;
}

std::optional<Eigen::Isometry3d> World::body_pose(BodyId body, double t) const {
  if (body < 1 || body > kinds_.size()) return std::nullopt;
  switch (kinds_[body - 1u]) {
    case Kind::box: return scene_.object_transform(hand_angle(t));
    case Kind::ball: return ball_.pose(t);
    case Kind::slider: return slider_.pose(t);
    case Kind::arm_upper: return arm_.poses(t)[0];
    case Kind::arm_fore: return arm_.poses(t)[1];
  }
  return std::nullopt;
}

std::string World::object_name(BodyId id) const {
  const BodyId b = first_body(id);
  if (b == kBackground) return "none";
  switch (kinds_[b - 1u]) {
    case Kind::box: return "box";
    case Kind::ball: return "ball";
    case Kind::slider: return "slider";
    case Kind::arm_upper:
    case Kind::arm_fore: return "arm";
  }
  return "none";
}

ObjectPoses World::body_poses(double t) const {
  ObjectPoses poses;
  for (std::size_t k = 1; k <= body_count(); ++k) poses.push_back(body_pose(static_cast<BodyId>(k), t));
  return poses;
}

bool World::object_moves(BodyId id, double t0, double t1) const {
  const BodyId b = first_body(id);
  if (b == kBackground) return false;
  switch (kinds_[b - 1u]) {
    case Kind::box: return hand_angle(t1) != hand_angle(t0);
    case Kind::ball: return ball_.pose(t0).has_value() || ball_.pose(t1).has_value();  // a ball in flight always moves
    case Kind::slider: return slider_.moves(t0, t1);
    case Kind::arm_upper:
    case Kind::arm_fore: return arm_.moves(t0, t1);
  }
  return false;
}

double World::max_displacement(double t0, double t1) const {
  const CameraPose p0 = pose(t0), p1 = pose(t1);
  double worst = 0;
  const auto track = [&](const Eigen::Vector3d& world0, const Eigen::Vector3d& world1, bool near_sensor_only = false) {
    const auto a = camera_.project(p0, world0), b = camera_.project(p1, world1);
    if (!a || !b) return;
    if (near_sensor_only) {
      const auto off = [&](const Eigen::Vector2d& q) {
        constexpr double margin = 16;  // px
        return q.x() < -margin || q.y() < -margin || q.x() > camera_.width + margin || q.y() > camera_.height + margin;
      };
      if (off(*a) && off(*b)) return;
    }
    worst = std::max(worst, (*a - *b).norm());
  };
  for (const double u : {0.0, camera_.cx, double(camera_.width)})
    for (const double v : {0.0, camera_.cy, double(camera_.height)})
      for (const double depth : {0.3, 3.0}) {
        const Eigen::Vector3d world = p0.rotation * (camera_.ray(u, v) * depth) + p0.center;
        track(world, world);
      }
  const auto c0 = object_corners(t0), c1 = object_corners(t1);
  for (std::size_t k = 0; k < 8; ++k) track(c0[k], c1[k]);
  for (std::size_t b = 2; b <= body_count(); ++b) {
    const auto o0 = body_pose(static_cast<BodyId>(b), t0), o1 = body_pose(static_cast<BodyId>(b), t1);
    if (!o0 || !o1) continue;
    for (const Eigen::Vector3d& point : scene_.hulls[b - 1]) track(*o0 * point, *o1 * point, true);
  }
  return worst;
}

std::optional<RegionOfInterest> World::object_box(BodyId id, double t) const {
  if (id < 1 || id > object_count()) return std::nullopt;
  const CameraPose p = pose(t);
  double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
  for (std::size_t b = 1; b <= body_count(); ++b) {
    if (scene_.object_of(static_cast<BodyId>(b)) != id) continue;
    const auto o = body_pose(static_cast<BodyId>(b), t);
    if (!o) return std::nullopt;
    for (const Eigen::Vector3d& point : scene_.hulls[b - 1]) {
      const auto q = camera_.project(p, *o * point);
      if (!q) return std::nullopt;
      x0 = std::min(x0, q->x()), x1 = std::max(x1, q->x()), y0 = std::min(y0, q->y()), y1 = std::max(y1, q->y());
    }
  }
  RegionOfInterest r;
  r.t = static_cast<std::int64_t>(std::llround(t * 1e6));
  r.x_min = std::max(0, static_cast<int>(std::floor(x0)));
  r.y_min = std::max(0, static_cast<int>(std::floor(y0)));
  r.x_max = std::min(camera_.width - 1, static_cast<int>(std::floor(x1)));
  r.y_max = std::min(camera_.height - 1, static_cast<int>(std::floor(y1)));
  if (r.x_min > r.x_max || r.y_min > r.y_max) return std::nullopt;
  return r;
}

ImageVelocity World::velocity(const RenderedFrame& frame, std::size_t pixel, double t0, double t1, const CameraPose& p0,
                              const CameraPose& p1) const {
  const std::int32_t q = frame.centre_quad[pixel];
  if (q < 0) return {};
  const Quad& quad = scene_.quads[static_cast<std::size_t>(q)];
  const Eigen::Vector3d local = quad.origin + quad.axis_u * frame.centre_s[pixel] + quad.axis_v * frame.centre_t[pixel];
  Eigen::Vector3d w0 = local, w1 = local;
  if (quad.body != kBackground) {
    const auto o0 = body_pose(quad.body, t0), o1 = body_pose(quad.body, t1);
    if (!o0 || !o1) return {};
    w0 = *o0 * local;
    w1 = *o1 * local;
  }
  const auto a = camera_.project(p0, w0), b = camera_.project(p1, w1);
  if (!a || !b) return {};
  const double dt = t1 - t0;
  return {static_cast<float>((b->x() - a->x()) / dt), static_cast<float>((b->y() - a->y()) / dt)};
}

}  // namespace imd::sim
