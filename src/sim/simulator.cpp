#include "sim/simulator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>

#include "events/ground_truth.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "io/proprioception_logs.hpp"
#include "io/recording.hpp"
#include "sim/event_generator.hpp"
#include "sim/head_kinematics.hpp"
#include "sim/pinhole_camera.hpp"
#include "sim/renderer.hpp"
#include "sim/scene.hpp"
#include "sim/trajectories.hpp"
#include "version.hpp"

namespace imd::sim {

namespace {

// Sub-seeds of the one seed, so that changing one part (say noise) leaves the others alike.
std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t part) {
  std::seed_seq s{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32), static_cast<std::uint32_t>(part)};
  std::array<std::uint32_t, 2> out;
  s.generate(out.begin(), out.end());
  return (std::uint64_t{out[0]} << 32) | out[1];
}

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

class World {
 public:
  World(const SimulationConfig& c)
      : config_(c), scene_(make_scene(c.scene, c.hand, derive_seed(c.seed, 1))),
        camera_(PinholeCamera::with_fov(c.width, c.height, c.fov_deg)), head_(make_head(c)),
        hand_(c.hand_motion, c.duration_s, derive_seed(c.seed, 3)) {}

  const Scene& scene() const { return scene_; }
  const PinholeCamera& camera() const { return camera_; }
  CameraPose pose(double t_s) const { return left_eye_pose(head_.joints(t_s)); }
  JointVector joints(double t_s) const { return head_.joints(t_s); }
  double hand_angle(double t_s) const { return hand_.angle_deg(t_s); }

  // The largest image displacement between t0 and t1 of probe points: rays through the image
  // corners and centre at the nearest and farthest depths (camera motion), and the box's corners.
  double max_displacement(double t0, double t1) const {
    const CameraPose p0 = pose(t0), p1 = pose(t1);
    double worst = 0;
    const auto track = [&](const Eigen::Vector3d& world0, const Eigen::Vector3d& world1) {
      const auto a = camera_.project(p0, world0), b = camera_.project(p1, world1);
      if (a && b) worst = std::max(worst, (*a - *b).norm());
    };
    for (const double u : {0.0, camera_.cx, double(camera_.width)})
      for (const double v : {0.0, camera_.cy, double(camera_.height)})
        for (const double depth : {0.3, 3.0}) {
          const Eigen::Vector3d world = p0.rotation * (camera_.ray(u, v) * depth) + p0.center;
          track(world, world);
        }
    const Eigen::Isometry3d o0 = scene_.object_transform(hand_angle(t0)), o1 = scene_.object_transform(hand_angle(t1));
    const Eigen::Vector3d half = scene_.hand.size / 2;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = scene_.hand.offset + Eigen::Vector3d(k & 1 ? half.x() : -half.x(),
                                                                          k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
      track(o0 * corner, o1 * corner);
    }
    return worst;
  }

  // The object's bounding box in the image, if any of it is in front of the camera and on the sensor.
  std::optional<RegionOfInterest> roi(double t_s) const {
    const CameraPose p = pose(t_s);
    const Eigen::Isometry3d o = scene_.object_transform(hand_angle(t_s));
    const Eigen::Vector3d half = scene_.hand.size / 2;
    double x0 = 1e18, y0 = 1e18, x1 = -1e18, y1 = -1e18;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d corner = scene_.hand.offset + Eigen::Vector3d(k & 1 ? half.x() : -half.x(),
                                                                          k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z());
      const auto q = camera_.project(p, o * corner);
      if (!q) return std::nullopt;
      x0 = std::min(x0, q->x()), x1 = std::max(x1, q->x()), y0 = std::min(y0, q->y()), y1 = std::max(y1, q->y());
    }
    RegionOfInterest r;
    r.t = static_cast<std::int64_t>(std::llround(t_s * 1e6));
    r.x_min = std::max(0, static_cast<int>(std::floor(x0)));
    r.y_min = std::max(0, static_cast<int>(std::floor(y0)));
    r.x_max = std::min(camera_.width - 1, static_cast<int>(std::floor(x1)));
    r.y_max = std::min(camera_.height - 1, static_cast<int>(std::floor(y1)));
    if (r.x_min > r.x_max || r.y_min > r.y_max) return std::nullopt;
    return r;
  }

  // Image velocity (px/s) of the surface point seen at a pixel's centre in `frame` (rendered at
  // t0), followed to t1.
  ImageVelocity velocity(const RenderedFrame& frame, std::size_t pixel, double t0, double t1, const CameraPose& p0,
                         const CameraPose& p1) const {
    const std::int32_t q = frame.centre_quad[pixel];
    if (q < 0) return {};
    const Quad& quad = scene_.quads[static_cast<std::size_t>(q)];
    const Eigen::Vector3d local = quad.origin + quad.axis_u * frame.centre_s[pixel] + quad.axis_v * frame.centre_t[pixel];
    Eigen::Vector3d w0 = local, w1 = local;
    if (quad.body == Body::object) {
      w0 = scene_.object_transform(hand_angle(t0)) * local;
      w1 = scene_.object_transform(hand_angle(t1)) * local;
    }
    const auto a = camera_.project(p0, w0), b = camera_.project(p1, w1);
    if (!a || !b) return {};
    const double dt = t1 - t0;
    return {static_cast<float>((b->x() - a->x()) / dt), static_cast<float>((b->y() - a->y()) / dt)};
  }

 private:
  const SimulationConfig& config_;
  Scene scene_;
  PinholeCamera camera_;
  HeadTrajectory head_;
  HandTrajectory hand_;
};

std::vector<JointSample> encoder_log(const World& world, const SimulationConfig& c) {
  std::mt19937_64 rng(derive_seed(c.seed, 4));
  std::normal_distribution<double> noise(0.0, c.encoder_noise_deg);
  std::vector<JointSample> out;
  const double period = 1.0 / c.encoder_rate_hz;
  for (std::int64_t k = 0; static_cast<double>(k) * period <= c.duration_s + 1e-12; ++k) {
    const double t = static_cast<double>(k) * period;
    JointSample s;
    s.t = static_cast<std::int64_t>(std::llround(t * 1e6));
    for (const double q : world.joints(t)) {
      double reading = q + (c.encoder_noise_deg > 0 ? noise(rng) : 0.0);
      if (c.encoder_resolution_deg > 0) reading = std::round(reading / c.encoder_resolution_deg) * c.encoder_resolution_deg;
      s.q.push_back(reading);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

SimulationSummary simulate(const SimulationConfig& c, const std::string& out_dir, const SimulationProgress& progress) {
  validate(c);
  const auto start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);
  const RecordingPaths paths{out_dir};
  const World world(c);
  const PinholeCamera& camera = world.camera();
  Renderer renderer(world.scene(), camera, c.supersampling, c.threads);
  EventGenerator pixels(camera.width, camera.height, c.pixels, derive_seed(c.seed, 5));

  NativeWriter events_out(paths.events(), {static_cast<std::uint32_t>(camera.width), static_cast<std::uint32_t>(camera.height)});
  EventArrayWriter<EventLabel> labels_out(paths.labels());
  EventArrayWriter<ImageVelocity> velocity_out(paths.velocity());

  SimulationSummary summary;
  summary.duration_s = c.duration_s;
  RenderedFrame previous, current;
  renderer.render(world.pose(0), world.hand_angle(0), previous);
  pixels.start(previous.log_intensity);
  std::vector<PixelEvent> step_events;
  EventBuffer events;
  std::vector<EventLabel> labels;
  std::vector<ImageVelocity> velocities;
  std::vector<RegionOfInterest> roi;
  const double period_s = c.roi_period_us * 1e-6;
  std::int64_t next_roi = 0;
  double t = 0, last_report = 0;
  const double max_step = c.max_step_us * 1e-6;
  while (t < c.duration_s) {
    // The longest step (up to max_step) that keeps every probe within max_shift_px.
    double dt = std::min(max_step, c.duration_s - t);
    const double shift = world.max_displacement(t, t + dt);
    if (shift > c.max_shift_px) dt = std::max(dt * c.max_shift_px / shift, 1e-6);
    const double t1 = std::min(t + dt, c.duration_s);
    const CameraPose p0 = world.pose(t), p1 = world.pose(t1);
    renderer.render(p1, world.hand_angle(t1), current);
    step_events.clear();
    pixels.step(current.log_intensity, t * 1e6, t1 * 1e6, step_events);
    events.clear();
    labels.clear();
    velocities.clear();
    for (const PixelEvent& pe : step_events) {
      const auto pixel = static_cast<std::size_t>(pe.pixel);
      const auto x = static_cast<std::uint16_t>(pixel % static_cast<std::size_t>(camera.width));
      const auto y = static_cast<std::uint16_t>(pixel / static_cast<std::size_t>(camera.width));
      events.push_back(make_event(static_cast<std::int64_t>(std::floor(pe.t_us)), x, y, pe.p));
      const bool object = !pe.noise && (previous.sees_object[pixel] || current.sees_object[pixel]);
      labels.push_back(object ? EventLabel::object : EventLabel::background);
      velocities.push_back(world.velocity(previous, pixel, t, t1, p0, p1));
      summary.object_events += object;
      summary.noise_events += pe.noise;
    }
    events_out.write(events);
    labels_out.write(labels);
    velocity_out.write(velocities);
    summary.events += events.size();
    ++summary.frames;
    for (; static_cast<double>(next_roi) * period_s <= t1 && static_cast<double>(next_roi) * period_s < c.duration_s; ++next_roi)
      if (const auto r = world.roi(static_cast<double>(next_roi) * period_s)) roi.push_back(*r);
    std::swap(previous, current);
    t = t1;
    if (progress && t - last_report >= 0.1) {
      progress(t, summary.events);
      last_report = t;
    }
  }
  write_joint_log(paths.joints(), encoder_log(world, c));
  write_roi_log(paths.roi(), roi);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const nlohmann::json meta = {
      {"format", "imd recording"},
      {"version", 1},
      {"program", std::string("imd ") + kImdVersion},
      {"source", "imd simulate"},
      {"sensor", {{"width", camera.width}, {"height", camera.height}}},
      {"intrinsics", {{"fx", camera.fx}, {"fy", camera.fy}, {"cx", camera.cx}, {"cy", camera.cy}}},
      {"joints", {"neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"}},
      {"events", summary.events},
      {"object_events", summary.object_events},
      {"noise_events", summary.noise_events},
      {"frames", summary.frames},
      {"duration_s", c.duration_s},
      {"config", to_json(c)}};
  AtomicOutput meta_out(paths.meta());
  meta_out.write(meta.dump(2) + "\n");
  events_out.commit();
  labels_out.commit();
  velocity_out.commit();
  meta_out.commit();
  return summary;
}

}  // namespace imd::sim
