#include "sim/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>

#include "events/ground_truth.hpp"
#include "events/object_id.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "io/proprioception_logs.hpp"
#include "io/recording.hpp"
#include "sim/event_generator.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"
#include "version.hpp"

namespace imd::sim {

namespace {

std::vector<JointSample> encoder_log(const World& world, const SimulationConfig& c) {
  std::mt19937_64 rng(derive_seed(c.seed, 4));
  std::normal_distribution<double> noise(0.0, c.encoder_noise_deg);
  std::vector<JointSample> out;
  const double period = 1.0 / c.encoder_rate_hz;
  for (std::int64_t k = 0; static_cast<double>(k) * period <= c.duration_s + 1e-12; ++k) {
    const double t = static_cast<double>(k) * period;
    JointSample s;
    s.t = static_cast<std::int64_t>(std::llround(t * 1e6)) - c.log_offset_us;
    for (const double q : world.joints(t)) {
      double reading = q + (c.encoder_noise_deg > 0 ? noise(rng) : 0.0);
      if (c.encoder_resolution_deg > 0) reading = std::round(reading / c.encoder_resolution_deg) * c.encoder_resolution_deg;
      s.q.push_back(reading);
    }
    out.push_back(std::move(s));
  }
  return out;
}

// The rig's gyroscope: the true angular velocity in the camera frame, plus its bias and noise.
void write_gyro_log(const std::string& path, const World& world, const SimulationConfig& c) {
  std::mt19937_64 rng(derive_seed(c.seed, 9));
  std::normal_distribution<double> noise(0.0, c.gyro.noise_deg_s);
  const RotationRig& rig = *world.rig();
  AtomicOutput out(path);
  std::string text = "# t_us gx gy gz: gyroscope, deg/s, camera frame (x right, y down, z forward)\n";
  const double period = 1.0 / c.gyro.rate_hz;
  char line[96];
  for (std::int64_t k = 0; static_cast<double>(k) * period <= c.duration_s + 1e-12; ++k) {
    const double t = static_cast<double>(k) * period;
    const Eigen::Vector3d g = rig.angular_velocity_deg_s(t) + rig.bias_deg_s();
    double reading[3];
    for (int a = 0; a < 3; ++a) reading[a] = g[a] + (c.gyro.noise_deg_s > 0 ? noise(rng) : 0.0);
    std::snprintf(line, sizeof line, "%lld %.4f %.4f %.4f\n", static_cast<long long>(std::llround(t * 1e6) - c.log_offset_us), reading[0], reading[1],
                  reading[2]);
    text += line;
    if (text.size() > (1u << 20)) {  // written as it goes: a day at 1 kHz is gigabytes
      out.write(text);
      text.clear();
    }
  }
  out.write(text);
  out.commit();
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
  EventArrayWriter<ObjectId> ids_out(paths.object_ids());

  SimulationSummary summary;
  summary.duration_s = c.duration_s;
  RenderedFrame previous, current;
  renderer.render(world.pose(0), world.body_poses(0), previous);
  pixels.start(previous.log_intensity);
  std::vector<PixelEvent> step_events;
  EventBuffer events;
  std::vector<EventLabel> labels;
  std::vector<ImageVelocity> velocities;
  std::vector<ObjectId> ids;
  std::vector<RegionOfInterest> roi;
  std::vector<ObjectBox> boxes;
  const std::size_t objects = world.object_count();
  std::vector<std::uint8_t> moving(objects + 1, 0);  // per object in this step; [0] the background
  summary.events_by_object.assign(objects + 1, 0);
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
    renderer.render(p1, world.body_poses(t1), current);
    step_events.clear();
    pixels.step(current.log_intensity, t * 1e6, t1 * 1e6, step_events);
    events.clear();
    labels.clear();
    velocities.clear();
    ids.clear();
    // An object is independent motion only while it moves (the box while the hand turns it);
    // paused, its events come from the head's motion like the room's. An event is the object's
    // the pixel sees now if that one moves, else the one it saw at the last frame if that one does.
    for (std::size_t k = 1; k <= objects; ++k) moving[k] = world.object_moves(static_cast<BodyId>(k), t, t1);
    for (const PixelEvent& pe : step_events) {
      const auto pixel = static_cast<std::size_t>(pe.pixel);
      const auto x = static_cast<std::uint16_t>(pixel % static_cast<std::size_t>(camera.width));
      const auto y = static_cast<std::uint16_t>(pixel / static_cast<std::size_t>(camera.width));
      events.push_back(make_event(static_cast<std::int64_t>(std::floor(pe.t_us)), x, y, pe.p));
      BodyId id = kBackground;
      if (pe.source == EventSource::scene) {
        if (moving[current.sees_object[pixel]]) id = current.sees_object[pixel];
        else if (moving[previous.sees_object[pixel]]) id = previous.sees_object[pixel];
      }
      const bool object = id != kBackground;
      labels.push_back(object ? EventLabel::object : EventLabel::background);
      ids.push_back(static_cast<ObjectId>(id));
      velocities.push_back(world.velocity(previous, pixel, t, t1, p0, p1));
      summary.object_events += object;
      ++summary.events_by_object[id];
      summary.noise_events += pe.source == EventSource::noise;
      summary.hot_pixel_events += pe.source == EventSource::hot_pixel;
      summary.flicker_events += pe.source == EventSource::flicker;
    }
    events_out.write(events);
    labels_out.write(labels);
    velocity_out.write(velocities);
    ids_out.write(ids);
    summary.events += events.size();
    ++summary.frames;
    for (; static_cast<double>(next_roi) * period_s <= t1 && static_cast<double>(next_roi) * period_s < c.duration_s; ++next_roi) {
      const double t_roi = static_cast<double>(next_roi) * period_s;
      for (std::size_t k = 1; k <= objects; ++k) {
        const auto id = static_cast<BodyId>(k);
        if (!world.object_moves(id, t_roi, t_roi + period_s)) continue;  // it rests
        if (const auto r = world.object_box(id, t_roi)) {
          if (id == 1) roi.push_back(*r);
          boxes.push_back({static_cast<std::uint32_t>(id), *r});
        }
      }
    }
    std::swap(previous, current);
    t = t1;
    if (progress && t - last_report >= 0.1) {
      progress(t, summary.events);
      last_report = t;
    }
  }
  if (c.rig == RigMode::head) write_joint_log(paths.joints(), encoder_log(world, c));
  else {
    write_gyro_log(paths.dir + "/imu.txt", world, c);
    std::filesystem::remove(paths.joints());  // an older recording's: readers would take it before imu.txt
  }
  write_roi_log(paths.roi(), roi);
  write_object_boxes(paths.objects(), boxes);
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json object_list = nlohmann::json::array();
  for (std::size_t k = 1; k <= objects; ++k)
    object_list.push_back({{"id", k}, {"name", world.object_name(static_cast<BodyId>(k))}, {"events", summary.events_by_object[k]}});
  const nlohmann::json meta = {
      {"format", "imd recording"},
      {"version", 1},
      {"program", std::string("imd ") + kImdVersion},
      {"source", "imd simulate"},
      {"sensor", {{"width", camera.width}, {"height", camera.height}}},
      {"intrinsics", {{"fx", camera.fx}, {"fy", camera.fy}, {"cx", camera.cx}, {"cy", camera.cy}}},
      {"rig", c.rig == RigMode::head ? "head" : "gyro"},
      {"events", summary.events},
      {"object_events", summary.object_events},
      {"noise_events", summary.noise_events},
      {"hot_pixel_events", summary.hot_pixel_events},
      {"hot_pixels", pixels.hot_pixels().size()},
      {"flicker_events", summary.flicker_events},
      {"frames", summary.frames},
      {"objects", object_list},
      {"duration_s", c.duration_s},
      {"config", to_json(c)}};
  nlohmann::json full = meta;
  if (c.rig == RigMode::head) {
    full["joints"] = {"neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt", "eyes_version", "eyes_vergence"};
  } else {
    const Eigen::Vector3d& b = world.rig()->bias_deg_s();
    full["imu"] = {{"file", "imu.txt"}, {"rate_hz", c.gyro.rate_hz}, {"frame", "camera: x right, y down, z forward"},
                   {"bias_deg_s", {b.x(), b.y(), b.z()}}, {"noise_deg_s", c.gyro.noise_deg_s}};
  }
  AtomicOutput meta_out(paths.meta());
  meta_out.write(full.dump(2) + "\n");
  events_out.commit();
  labels_out.commit();
  velocity_out.commit();
  ids_out.commit();
  meta_out.commit();
  return summary;
}

}  // namespace imd::sim
