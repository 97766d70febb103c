// Whole simulations: reproducibility, ground truth, the recording folder.

#include "sim/simulator.hpp"

#include <filesystem>
#include <utility>
#include <fstream>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "events/object_id.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "io/proprioception_logs.hpp"
#include "io/recording.hpp"
#include "sim/renderer.hpp"
#include "sim/world.hpp"
#include "test_support.hpp"

namespace imd::sim {
namespace {

SimulationConfig short_config(const std::string& preset, double duration_s, std::uint64_t seed = 1) {
  SimulationConfig c = preset_config(preset);
  c.duration_s = duration_s;
  c.seed = seed;
  return c;
}

template <typename T>
std::vector<T> read_array(const std::string& path) {
  EventArrayReader<T> r(path);
  std::vector<T> out(r.count());
  r.read(out);
  return out;
}

TEST(Simulator, TheSameSeedGivesTheSameBytesAndAnotherSeedAnotherWorld) {
  test::TempDir dir;
  const auto a = dir.file("a"), b = dir.file("b"), c = dir.file("c");
  const auto config = [](std::uint64_t seed) {
    SimulationConfig s = short_config("test-hand-140", 0.3, seed);
    s.hand_motion.pause_min_s = s.hand_motion.pause_max_s = 0.05;  // the box moves within the 0.3 s: an ROI to compare
    return s;
  };
  simulate(config(5), a);
  simulate(config(5), b);
  simulate(config(6), c);
  for (const char* file : {"events.imdev", "labels.imdarr", "velocity.imdarr", "object_ids.imdarr", "joints.txt", "roi.txt",
                           "objects.txt", "meta.json"}) {
    EXPECT_EQ(test::read_bytes(a + "/" + file), test::read_bytes(b + "/" + file)) << file;
    if (std::string(file) != "meta.json") {
      EXPECT_NE(test::read_bytes(a + "/" + file), test::read_bytes(c + "/" + file)) << file;
    }
  }
  // Another seed is another room, not only other noise.
  const World w5(short_config("test-hand-140", 1, 5)), w6(short_config("test-hand-140", 1, 6));
  EXPECT_NE(w5.scene().quads[1].origin, w6.scene().quads[1].origin);
  EXPECT_NE(w5.joints(0.5), w6.joints(0.5));
}

TEST(Simulator, OnlyTheObjectMovingGivesOnlyObjectEventsInsideItsBox) {
  SimulationConfig c = short_config("test-hand-150", 1.5);
  c.head_mode = HeadMode::still;
  c.pixels.noise_rate_hz = 0;
  c.hand_motion.pause_min_s = c.hand_motion.pause_max_s = 0.1;
  test::TempDir dir;
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto labels = read_array<EventLabel>(rec.labels());
  ASSERT_EQ(labels.size(), events.size());
  ASSERT_GT(events.size(), 10000u) << "the turning box makes events";
  EXPECT_EQ(summary.object_events, events.size());
  for (std::size_t i = 0; i < labels.size(); ++i) ASSERT_EQ(labels[i], EventLabel::object) << "event " << i;
  // Every event lies in the box's image bounding box of the nearest 10 ms sample (±1 px for
  // the box's motion within 5 ms).
  const auto roi = read_roi_log(rec.roi());
  ASSERT_FALSE(roi.empty());
  std::size_t outside = 0;
  for (const Event& e : events) {
    const auto it = std::min_element(roi.begin(), roi.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.t - e.t) < std::abs(b.t - e.t);
    });
    RegionOfInterest grown = *it;
    grown.x_min -= 1, grown.y_min -= 1, grown.x_max += 1, grown.y_max += 1;
    outside += !grown.contains(e.x, e.y);
  }
  EXPECT_EQ(outside, 0u);
}

// The share of object events outside their object's objects.txt box of that 10 ms period
// (grown by `margin` px). A frame step may end a little after an object stopped (or begin a
// little before it started), so events in a period without their object's box count only where
// no period within a step (20 ms) has one either.
double share_outside_boxes(const EventBuffer& events, const std::vector<ObjectId>& ids, const std::vector<ObjectBox>& boxes,
                           std::int64_t period_us, int margin, std::size_t* object_events = nullptr) {
  std::map<std::pair<std::int64_t, std::uint32_t>, RegionOfInterest> by_period;
  for (const ObjectBox& b : boxes) by_period[{b.box.t / period_us, b.id}] = b.box;
  std::size_t outside = 0, total = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (ids[i] == ObjectId::none) continue;
    ++total;
    const std::int64_t period = events[i].t / period_us;
    const auto id = static_cast<std::uint32_t>(ids[i]);
    const auto it = by_period.find({period, id});
    if (it == by_period.end()) {
      bool near = false;  // a frame step is at most 20 ms: two periods
      for (const std::int64_t d : {-2, -1, 1, 2}) near = near || by_period.contains({period + d, id});
      outside += !near;
      continue;
    }
    RegionOfInterest grown = it->second;
    grown.x_min -= margin, grown.y_min -= margin, grown.x_max += margin, grown.y_max += margin;
    outside += !grown.contains(events[i].x, events[i].y);
  }
  if (object_events) *object_events = total;
  return total == 0 ? 0.0 : static_cast<double>(outside) / static_cast<double>(total);
}

TEST(Simulator, ObjectIdsAreTheLabelsAndObjectsTxtHoldsEachObjectsEvents) {
  SimulationConfig c = short_config("test-hand-150", 0.5, 4);
  c.hand_motion.pause_min_s = c.hand_motion.pause_max_s = 0.1;
  test::TempDir dir;
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto labels = read_array<EventLabel>(rec.labels());
  const auto ids = read_array<ObjectId>(rec.object_ids());
  ASSERT_EQ(ids.size(), events.size());
  ASSERT_EQ(labels.size(), events.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ASSERT_EQ(labels[i] == EventLabel::object, ids[i] != ObjectId::none) << "event " << i;
    ASSERT_LE(static_cast<std::uint32_t>(ids[i]), 1u) << "one object: ids 0 or 1";
  }
  ASSERT_EQ(summary.events_by_object.size(), 2u);
  EXPECT_EQ(summary.events_by_object[1], summary.object_events);
  EXPECT_GT(summary.object_events, 5000u);
  // With one object, objects.txt is roi.txt with the object's number.
  const auto boxes = read_object_boxes(rec.objects());
  const auto roi = read_roi_log(rec.roi());
  ASSERT_EQ(boxes.size(), roi.size());
  ASSERT_GT(boxes.size(), 20u);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    EXPECT_EQ(boxes[k].id, 1u);
    EXPECT_EQ(boxes[k].box, roi[k]);
  }
  std::size_t object_events = 0;
  // The box turns at 150 °/s: its edges move a few pixels in 10 ms.
  EXPECT_LT(share_outside_boxes(events, ids, boxes, 10000, 2, &object_events), 0.005);
  EXPECT_EQ(share_outside_boxes(events, ids, boxes, 10000, 5), 0.0);
  EXPECT_EQ(object_events, summary.object_events);
}

TEST(Simulator, TheNoisyPresetsBackgroundActivityHotPixelsAndLampAreBackground) {
  const SimulationConfig c = short_config("test-noise", 0.3, 2);
  test::TempDir dir;
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto labels = read_array<EventLabel>(rec.labels());
  const auto ids = read_array<ObjectId>(rec.object_ids());
  ASSERT_EQ(ids.size(), events.size());
  const double pixels = 304.0 * 240.0;
  // 2 Hz per pixel over 0.3 s: 43,776 expected (standard deviation 209).
  EXPECT_NEAR(static_cast<double>(summary.noise_events), 2 * pixels * 0.3, 1000);
  // 36 hot pixels at 100-1000 Hz (550 on average): about 5,900 events.
  EXPECT_GT(summary.hot_pixel_events, 3000u);
  EXPECT_LT(summary.hot_pixel_events, 9000u);
  // The lamp's 24 x 18 px fire an ON and an OFF burst per 10 ms: 140-420 events per pixel-second.
  EXPECT_GT(static_cast<double>(summary.flicker_events), 140 * 24 * 18 * 0.3);
  EXPECT_LT(static_cast<double>(summary.flicker_events), 420 * 24 * 18 * 0.3);
  std::ifstream meta_in(rec.meta());
  const auto meta = nlohmann::json::parse(meta_in);
  EXPECT_EQ(meta["hot_pixels"], 36);
  EXPECT_EQ(meta["flicker_events"], summary.flicker_events);
  EXPECT_EQ(meta["config"]["flicker"]["depth"], 0.2);
  std::size_t in_lamp = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(labels[i] == EventLabel::object, ids[i] != ObjectId::none);
    if (events[i].x >= 24 && events[i].x < 48 && events[i].y >= 20 && events[i].y < 38) {
      ++in_lamp;
      ASSERT_EQ(ids[i], ObjectId::none) << "the lamp's events are background";
    }
  }
  EXPECT_GE(in_lamp, summary.flicker_events);
}

TEST(Renderer, ThePixelsOfOverlappingObjectsCarryTheNearerOnesNumber) {
  Scene scene;
  scene.textures.push_back({4, 4, std::vector<float>(16, 0.5f)});
  const auto facing = [](double z, double half, BodyId body, bool disc) {
    return Quad{Eigen::Vector3d(-half, -half, z), Eigen::Vector3d(2 * half, 0, 0), Eigen::Vector3d(0, 2 * half, 0), 0, body, disc};
  };
  scene.quads.push_back(facing(3.0, 5.0, kBackground, false));  // a wall
  scene.quads.push_back(facing(1.0, 0.3, 2, true));             // a disc in front...
  scene.quads.push_back(facing(1.5, 0.7, 1, false));            // ...of a square, drawn after it
  scene.hulls.resize(2);
  const PinholeCamera camera = PinholeCamera::with_fov(64, 48, 60);
  Renderer renderer(scene, camera, 2, 1);
  RenderedFrame frame;
  const Eigen::Isometry3d here = Eigen::Isometry3d::Identity();
  renderer.render(CameraPose{}, ObjectPoses{here, here}, frame);
  const auto seen = [&](double x_m, double y_m, double z_m) {
    const auto p = camera.project(Eigen::Vector3d(x_m, y_m, z_m));
    return frame.sees_object[static_cast<std::size_t>(p->y()) * 64 + static_cast<std::size_t>(p->x())];
  };
  EXPECT_EQ(seen(0.0, 0.0, 1.0), 2) << "the disc, nearer, hides the square";
  EXPECT_EQ(seen(0.27, 0.27, 1.0), 1) << "inside the disc's square but outside the disc: the square";
  EXPECT_EQ(seen(0.6, 0.0, 1.5), 1);
  EXPECT_EQ(seen(1.62, 1.2, 3.0), 0) << "the wall";
  // Without the disc (out of the world), the square shows where it was.
  renderer.render(CameraPose{}, ObjectPoses{here, std::nullopt}, frame);
  EXPECT_EQ(seen(0.0, 0.0, 1.0), 1);
}

TEST(Simulator, EachMoversEventsCarryItsNumberInsideItsBoxAndTheBallFliesAtItsSpeed) {
  SimulationConfig c = short_config("test-multi", 0.8, 3);
  c.width = 160, c.height = 120;  // smaller frames, the same angles
  c.hand_motion.pause_min_s = c.hand_motion.pause_max_s = 0.05;
  c.ball.gap_min_s = c.ball.gap_max_s = 0.05;
  c.slider.pause_min_s = c.slider.pause_max_s = 0.05;
  test::TempDir dir;
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto labels = read_array<EventLabel>(rec.labels());
  const auto ids = read_array<ObjectId>(rec.object_ids());
  const auto velocity = read_array<ImageVelocity>(rec.velocity());
  ASSERT_EQ(ids.size(), events.size());
  ASSERT_EQ(summary.events_by_object.size(), 4u);
  std::vector<std::vector<double>> vx(4), speed(4);
  for (std::size_t i = 0; i < ids.size(); ++i) {
    ASSERT_EQ(labels[i] == EventLabel::object, ids[i] != ObjectId::none) << "event " << i;
    const auto id = static_cast<std::uint32_t>(ids[i]);
    ASSERT_LE(id, 3u);
    vx[id].push_back(std::abs(velocity[i].vx));
    speed[id].push_back(std::hypot(velocity[i].vx, velocity[i].vy));
  }
  for (std::uint32_t id = 1; id <= 3; ++id) EXPECT_GT(summary.events_by_object[id], 2000u) << "object " << id;
  const auto boxes = read_object_boxes(rec.objects());
  std::set<std::uint32_t> boxed;
  for (const ObjectBox& b : boxes) boxed.insert(b.id);
  EXPECT_EQ(boxed, (std::set<std::uint32_t>{1, 2, 3}));
  // The ball moves up to 7 px in a 10 ms period: within 10 px of its period's box.
  EXPECT_LT(share_outside_boxes(events, ids, boxes, 10000, 10), 0.002);
  const auto quantile = [](std::vector<double> v, double q) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1)), v.end());
    return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
  };
  // The ball's horizontal image speed is drawn from 400-700 px/s at the view's centre, and
  // perspective adds up to a third at its sides.
  EXPECT_GT(quantile(vx[2], 0.5), 400);
  EXPECT_LT(quantile(vx[2], 0.5), 700 * 1.35);
  EXPECT_LT(quantile(vx[2], 0.9), 700 * 1.4);
  // The slider moves with the background's flow at twice its speed.
  const double ratio = quantile(speed[3], 0.5) / quantile(speed[0], 0.5);
  EXPECT_GT(ratio, 1.6);
  EXPECT_LT(ratio, 2.4);
  const World world(c);
  ASSERT_FALSE(world.ball().throws().empty());
  EXPECT_EQ(world.object_name(2), "ball");
  EXPECT_EQ(world.object_name(3), "slider");
}

TEST(Simulator, ABallFlyingInFrontOfTheBoxHidesItAndItsEventsCarryTheBallsNumber) {
  // The head still, the box turning, the ball thrown flat (little gravity) 30 cm ahead, in
  // front of the box (40 cm), at the box's elevation.
  SimulationConfig c = short_config("test-multi", 0.45, 2);
  c.width = 160, c.height = 120;
  c.head_mode = HeadMode::still;
  c.pixels.noise_rate_hz = 0;
  c.hand_motion.pause_min_s = c.hand_motion.pause_max_s = 0.02;
  c.slider.enabled = false;
  c.ball.depth_min_m = c.ball.depth_max_m = 0.3;
  c.ball.radius_m = 0.02;
  c.ball.speed_min_px_s = c.ball.speed_max_px_s = 700;
  c.ball.gap_min_s = c.ball.gap_max_s = 0.02;
  c.ball.apex_min_deg = c.ball.apex_max_deg = -8;
  c.ball.gravity_m_s2 = 0.01;
  test::TempDir dir;
  simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto ids = read_array<ObjectId>(rec.object_ids());
  std::map<std::int64_t, RegionOfInterest> box_at;
  for (const ObjectBox& b : read_object_boxes(rec.objects()))
    if (b.id == 1) box_at[b.box.t / 10000] = b.box;
  // Events well inside the ball's disc where it is (from the world, at each event's time) while
  // that part of the image lies within the box's period box.
  const World world(c);
  std::size_t inside = 0, ball = 0, box = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double t = static_cast<double>(events[i].t) * 1e-6;
    const auto disc = world.body_pose(2, t);
    const auto under = box_at.find(events[i].t / 10000);
    if (!disc || under == box_at.end()) continue;
    const Eigen::Vector3d centre = world.pose(t).to_camera(disc->translation());
    const auto p = world.camera().project(centre);
    const double half = world.camera().fx * c.ball.radius_m / centre.z() / std::sqrt(2.0) - 1;
    const RegionOfInterest& r = under->second;
    if (p->x() - half < r.x_min || p->x() + half > r.x_max || p->y() - half < r.y_min || p->y() + half > r.y_max) continue;
    if (std::abs(events[i].x + 0.5 - p->x()) > half || std::abs(events[i].y + 0.5 - p->y()) > half) continue;
    ++inside;
    ball += ids[i] == static_cast<ObjectId>(2);
    box += ids[i] == static_cast<ObjectId>(1);
  }
  ASSERT_GT(inside, 1000u) << "the ball crosses the box";
  EXPECT_GT(static_cast<double>(ball) / static_cast<double>(inside), 0.97);
  EXPECT_LT(static_cast<double>(box) / static_cast<double>(inside), 0.01) << "the hidden box fires nothing there";
}

TEST(Simulator, AnArticulatedArmIsOneObjectOfTwoBodiesBoxedTogether) {
  SimulationConfig c = short_config("test-arm", 0.6, 5);
  c.width = 160, c.height = 120;
  c.hand_motion.pause_min_s = c.hand_motion.pause_max_s = 0.05;
  c.arm.pause_min_s = c.arm.pause_max_s = 0.05;
  const World world(c);
  EXPECT_EQ(world.body_count(), 3u);
  EXPECT_EQ(world.object_count(), 2u);
  EXPECT_EQ(world.object_name(2), "arm");
  // The forearm hangs from the upper arm's end, and both turn while the arm moves.
  const auto upper = world.body_pose(2, 0.3), fore = world.body_pose(3, 0.3);
  ASSERT_TRUE(upper && fore);
  EXPECT_LT((*upper * Eigen::Vector3d(c.arm.upper_length_m, 0, -0.01) - fore->translation()).norm(), 1e-12);
  EXPECT_TRUE(world.object_moves(2, 0.3, 0.31));
  EXPECT_FALSE(world.object_moves(2, 0.0, 0.04)) << "it starts with a pause";
  test::TempDir dir;
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  const EventBuffer events = test::read_all(reader);
  const auto ids = read_array<ObjectId>(rec.object_ids());
  ASSERT_EQ(ids.size(), events.size());
  for (const ObjectId id : ids) ASSERT_LE(static_cast<std::uint32_t>(id), 2u);
  EXPECT_GT(summary.events_by_object[2], 1000u);
  EXPECT_LT(share_outside_boxes(events, ids, read_object_boxes(rec.objects()), 10000, 3), 0.002);
}

TEST(Simulator, AGyroRigsImuLogIsItsTrueAngularVelocityPlusItsBiasAndNoJointsAreWritten) {
  SimulationConfig c = short_config("test-gyro", 0.5, 7);
  c.width = 160, c.height = 120;
  test::TempDir dir;
  simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  EXPECT_FALSE(std::filesystem::exists(rec.joints()));
  const auto imu = read_imu_log(rec.imu());
  ASSERT_EQ(imu.size(), 501u) << "1 kHz over 0.5 s, both ends";
  std::ifstream meta_in(rec.meta());
  const auto meta = nlohmann::json::parse(meta_in);
  EXPECT_EQ(meta["rig"], "gyro");
  const World world(c);
  ASSERT_TRUE(world.rig());
  const Eigen::Vector3d bias = world.rig()->bias_deg_s();
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(meta["imu"]["bias_deg_s"][static_cast<std::size_t>(a)].get<double>(), bias[a]);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), squares = Eigen::Vector3d::Zero();
  double fastest = 0;
  for (const ImuSample& s : imu) {
    const double t = static_cast<double>(s.t) * 1e-6;
    const Eigen::Vector3d truth = world.rig()->angular_velocity_deg_s(t);
    fastest = std::max(fastest, truth.norm());
    for (int a = 0; a < 3; ++a) {
      const double error = s.gyroscope[static_cast<std::size_t>(a)] - truth[a];
      sum[a] += error;
      squares[a] += error * error;
    }
    // The truth is the pose's rate of turn in the camera's axes: R(t + h) = R(t − h) exp(2h [ω]×).
    const double h = 1e-5;
    const Eigen::AngleAxisd turn(world.pose(t - h).rotation.transpose() * world.pose(t + h).rotation);
    EXPECT_LT((turn.axis() * turn.angle() / (2 * h) * 180 / M_PI - truth).norm(), 1e-3) << "t " << t;
  }
  const double n = static_cast<double>(imu.size());
  for (int a = 0; a < 3; ++a) {
    // The mean error is the bias within 4 standard errors of 0.1 °/s noise; the spread is the noise.
    EXPECT_NEAR(sum[a] / n, bias[a], 4 * 0.1 / std::sqrt(n)) << "axis " << a;
    const double spread = std::sqrt(squares[a] / n - (sum[a] / n) * (sum[a] / n));
    EXPECT_NEAR(spread, 0.1, 0.015) << "axis " << a;
  }
  EXPECT_GT(fastest, 5.0) << "it turns";
  EXPECT_LE(fastest, 60.0);
  // Over a long stretch the rate stays within the bound and reaches a good part of it.
  double peak = 0;
  for (double t = 0; t < 60; t += 0.01) peak = std::max(peak, world.rig()->angular_velocity_deg_s(t).norm());
  EXPECT_LE(peak, 60.0);
  EXPECT_GT(peak, 25.0);
}

TEST(Simulator, TheGyroPresetsTrainAThreeInputModelAndRun) {
  test::TempDir dir;
  const std::string train = dir.file("train"), test = dir.file("test"), model = dir.file("model"), run = dir.file("run");
  const std::string imd = test::imd_binary();
  for (const auto& [preset, out] : {std::pair{"train-gyro", train}, std::pair{"test-gyro", test}}) {
    const auto r = test::run_command(imd + " simulate --quiet --preset " + preset + " --duration 1 --geometry 160x120 --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const auto trained = test::run_command(imd + " train --quiet " + train + " --out " + model);
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  std::ifstream model_in(model + "/model.json");
  EXPECT_EQ(nlohmann::json::parse(model_in)["input_dimensions"], 3);
  const auto ran = test::run_command(imd + " run --quiet " + test + " --model " + model + " --out " + run);
  ASSERT_EQ(ran.exit_code, 0) << ran.output;
  EXPECT_TRUE(std::filesystem::exists(run + "/labelled.imdlab"));
}

TEST(Simulator, RoiContainsTheProjectedCornersOfTheBox) {
  const SimulationConfig c = short_config("test-hand-120", 5);
  const World world(c);
  int checked = 0;
  for (double t = 0; t < 5; t += 0.137) {
    const auto r = world.roi(t);
    if (!r) continue;
    ++checked;
    for (const Eigen::Vector3d& corner : world.object_corners(t)) {
      const auto p = world.camera().project(left_eye_pose(world.joints(t)), corner);
      ASSERT_TRUE(p);
      const double x = std::clamp(p->x(), 0.0, c.width - 1.0), y = std::clamp(p->y(), 0.0, c.height - 1.0);
      EXPECT_TRUE(r->contains(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)))) << "t " << t;
    }
  }
  EXPECT_GT(checked, 30);
}

TEST(Simulator, RecordingFolderHoldsAlignedGroundTruthEncodersAndMeta) {
  test::TempDir dir;
  const SimulationConfig c = short_config("test-head-5", 0.5);
  const auto summary = simulate(c, dir.path().string());
  const RecordingPaths rec{dir.path().string()};
  NativeReader reader(rec.events());
  EXPECT_EQ(reader.event_count(), summary.events);
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{304, 240}));
  EXPECT_EQ(read_array<EventLabel>(rec.labels()).size(), summary.events);
  const auto velocity = read_array<ImageVelocity>(rec.velocity());
  EXPECT_EQ(velocity.size(), summary.events);
  const double rate = static_cast<double>(summary.events) / c.duration_s;
  EXPECT_GT(rate, 1e5) << "realistic event rates: 0.1-3 M ev/s";
  EXPECT_LT(rate, 3e6);
  // Background events under head motion move at the speed the head turns: at 5 °/s and
  // f ≈ 263 px, about 23 px/s, never hundreds.
  const auto labels = read_array<EventLabel>(rec.labels());
  std::vector<double> speeds;
  for (std::size_t i = 0; i < velocity.size(); ++i)
    if (labels[i] == EventLabel::background) speeds.push_back(std::hypot(velocity[i].vx, velocity[i].vy));
  std::nth_element(speeds.begin(), speeds.begin() + static_cast<std::ptrdiff_t>(speeds.size() / 2), speeds.end());
  EXPECT_NEAR(speeds[speeds.size() / 2], 5 * M_PI / 180 * 263, 10.0);
  const auto joints = read_joint_log(rec.joints());
  EXPECT_EQ(joints.size(), 51u) << "100 Hz over 0.5 s, both ends";
  EXPECT_EQ(joints.front().q.size(), 6u);
  const World world(c);
  for (const auto& s : joints)
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(s.q[static_cast<std::size_t>(j)], world.joints(static_cast<double>(s.t) * 1e-6)[static_cast<std::size_t>(j)], 0.03);
  std::ifstream meta_in(rec.meta());
  const auto meta = nlohmann::json::parse(meta_in);
  EXPECT_EQ(meta["sensor"]["width"], 304);
  EXPECT_EQ(meta["config"]["preset"], "test-head-5");
  EXPECT_EQ(meta["config"]["head"]["speed_deg_s"], 5.0);
  EXPECT_EQ(meta["events"], summary.events);
  // The recorded config reproduces the recording.
  const SimulationConfig again = apply_json(SimulationConfig{}, meta["config"]);
  EXPECT_EQ(to_json(again), meta["config"]);
}

TEST(Simulator, PresetsFollowThePaperProtocol) {
  EXPECT_GE(preset_config("train").duration_s, 60);
  EXPECT_EQ(preset_config("train").hand_motion.speed_deg_s, 0);
  EXPECT_EQ(preset_config("train").head_mode, HeadMode::point_to_point);
  EXPECT_GT(preset_config("train").movement_durations_s.size(), 1u);
  for (const int speed : {120, 130, 140, 150}) {
    const auto c = preset_config("test-hand-" + std::to_string(speed));
    EXPECT_EQ(c.hand_motion.speed_deg_s, speed);
    EXPECT_EQ(c.head_speed_deg_s, preset_config("test-hand-120").head_speed_deg_s);
    EXPECT_GE(c.duration_s, 20);
  }
  for (const int speed : {3, 5, 10}) {
    const auto c = preset_config("test-head-" + std::to_string(speed));
    EXPECT_EQ(c.head_speed_deg_s, speed);
    EXPECT_EQ(c.hand_motion.speed_deg_s, preset_config("test-head-3").hand_motion.speed_deg_s);
    EXPECT_GE(c.duration_s, 20);
  }
  EXPECT_THROW(preset_config("test-hand-999"), std::invalid_argument);
  const auto noisy = preset_config("test-noise");
  EXPECT_EQ(noisy.pixels.noise_rate_hz, 2);
  EXPECT_GT(noisy.pixels.hot_pixel_fraction, 0);
  EXPECT_TRUE(noisy.pixels.flicker.active());
  EXPECT_EQ(noisy.hand_motion.speed_deg_s, 130);
  for (const auto& name : preset_names()) EXPECT_NO_THROW(validate(preset_config(name))) << name;
  EXPECT_EQ(preset_config("train-gyro").rig, RigMode::gyro);
  EXPECT_EQ(preset_config("train-gyro").hand_motion.speed_deg_s, 0);
  EXPECT_EQ(preset_config("test-gyro").hand_motion.speed_deg_s, 130);
  EXPECT_TRUE(preset_config("test-multi").ball.enabled);
  EXPECT_TRUE(preset_config("test-multi").slider.enabled);
  EXPECT_TRUE(preset_config("test-arm").arm.enabled);
}

TEST(Simulator, ConfigErrorsNameTheParameter) {
  const auto message = [](const nlohmann::json& j) {
    try {
      validate(apply_json(SimulationConfig{}, j));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({{"scene", {{"postrs", 3}}}}), "config /scene/postrs: unknown parameter");
  EXPECT_NE(message({{"sensor", {{"width", "wide"}}}}).find("config /sensor/width:"), std::string::npos);
  EXPECT_NE(message({{"head", {{"mode", "wobble"}}}}).find("config /head/mode: expected"), std::string::npos);
  EXPECT_NE(message({{"rig", {{"mode", "drone"}}}}).find("config /rig/mode: expected"), std::string::npos);
  EXPECT_NE(message({{"ball", {{"enabled", true}, {"speed_min_px_s", -1}}}}).find("ball: radius_m"), std::string::npos);
  EXPECT_NE(message({{"slider", {{"enabled", true}, {"flow_factor", 1}}}}).find("slider: size_m"), std::string::npos);
  EXPECT_NE(message({{"duration_s", -1}}).find("duration_s must be within"), std::string::npos);
  EXPECT_NE(message({{"logs", {{"offset_us", 1.5}}}}).find("config /logs/offset_us: expected whole microseconds"), std::string::npos);
  EXPECT_NE(message({{"logs", {{"offset_us", 18446744073709551615ULL}}}}).find("config /logs/offset_us:"), std::string::npos);
  EXPECT_NE(message({{"logs", {{"offset_us", -3600000001LL}}}}).find("logs offset_us must be within an hour"), std::string::npos);
  EXPECT_EQ(message({{"logs", {{"offset_us", -37400}}}}), "accepted");
  EXPECT_EQ(message({{"logs", {{"offsett_us", 1}}}}), "config /logs/offsett_us: unknown parameter");
  EXPECT_NE(message({{"pixels", {{"contrast_on", 0}}}}).find("pixels: contrasts > 0"), std::string::npos);
  EXPECT_NE(message({{"pixels", {{"hot_pixel_fraction", 0.5}}}}).find("hot_pixel_fraction within"), std::string::npos);
  EXPECT_NE(message({{"flicker", {{"x", 300}, {"width", 10}}}}).find("flicker: the rectangle"), std::string::npos);
  EXPECT_NE(message({{"pixels", {{"contrast_sigma", 0.5}}}}).find("contrast_sigma at most"), std::string::npos);
  EXPECT_EQ(message({{"scene", {{"posters", 3}}}, {"hand", {{"pivot_m", {0.1, 0.0, 0.5}}}}}), "accepted");
}

TEST(Simulator, CommandLineSimulatesAndRendersFrames) {
  test::TempDir dir;
  const std::string rec = dir.file("rec"), frames = dir.file("frames");
  const auto sim = test::run_command(test::imd_binary() +
                                     " simulate --preset test-hand-130 --duration 0.2 --seed 3 --geometry 320x200 --json --out " + rec);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  const auto summary = nlohmann::json::parse(sim.output);
  EXPECT_GT(summary["events"].get<int>(), 1000);
  NativeReader reader(RecordingPaths{rec}.events());
  EXPECT_EQ(reader.info().geometry, (SensorGeometry{320, 200}));
  const auto render = test::run_command(test::imd_binary() + " render --quiet --window 20ms " + rec + " --out " + frames);
  ASSERT_EQ(render.exit_code, 0) << render.output;
  std::ifstream index_in(frames + "/frames.json");
  const auto index = nlohmann::json::parse(index_in);
  ASSERT_EQ(index["frames"].size(), 10u);
  std::uint64_t total = 0;
  for (const auto& f : index["frames"]) {
    total += f["events"].get<std::uint64_t>();
    EXPECT_EQ(test::read_bytes(frames + "/" + f["file"].get<std::string>()).substr(1, 3), "PNG");
  }
  EXPECT_EQ(total, summary["events"].get<std::uint64_t>());
  const auto bad = test::run_command(test::imd_binary() + " simulate --preset test-hand-999 --out " + dir.file("x"));
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.output.find("unknown preset \"test-hand-999\""), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace imd::sim
