// The ego-motion-compensated time image baseline (bench/time_image_baseline): on a synthetic
// recording built here, a textured background sliding at a known velocity (what the hand-written
// model predicts from the gyro log) and a textured block moving otherwise, the labels land on the
// block's events; with the block moving with the background nothing is labelled; bad input
// exits non-zero with a message and leaves no output behind.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../../bench/time_image.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

constexpr SensorGeometry kTimeImageSensor{160, 120};

// Events of a scene of dots: each dot, where it is visible, gives three events (a little apart in
// time, like an edge crossing three contrast steps) each time its position enters a new pixel.
// The background's dots (1 per 30 px²) slide at `background` px/s; a 36 × 36 px block of denser
// dots (1 per 8 px², a textured box), which hides the background behind it, starts at (100, 30)
// and moves at `block` px/s.
struct DotScene {
  EventBuffer events;
  std::vector<std::uint8_t> object;  // per event: 1 from the block
};

DotScene dot_scene(std::array<double, 2> background, std::array<double, 2> block, double seconds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  struct Dot {
    double x, y;
    bool object;
  };
  std::vector<Dot> dots;
  // Background dots over the area the sensor sees during the recording.
  const double x0 = -5 - std::max(0.0, background[0]) * seconds, x1 = 165 - std::min(0.0, background[0]) * seconds;
  const double y0 = -5 - std::max(0.0, background[1]) * seconds, y1 = 125 - std::min(0.0, background[1]) * seconds;
  for (int i = 0; i < static_cast<int>((x1 - x0) * (y1 - y0) / 30); ++i) dots.push_back({x0 + u(rng) * (x1 - x0), y0 + u(rng) * (y1 - y0), false});
  const double side = 36, bx0 = 100, by0 = 30;
  for (int i = 0; i < static_cast<int>(side * side / 8); ++i) dots.push_back({u(rng) * side, u(rng) * side, true});  // 1 per 8 px²
  struct TaggedDotEvent {
    Event e;
    std::uint8_t object;
  };
  std::vector<TaggedDotEvent> all;
  const std::int64_t step_us = 100;
  std::vector<std::array<int, 2>> last(dots.size(), {-1000, -1000});
  for (std::int64_t t = 0; t < static_cast<std::int64_t>(seconds * 1e6); t += step_us) {
    const double s = static_cast<double>(t) * 1e-6;
    const double block_x = bx0 + block[0] * s, block_y = by0 + block[1] * s;
    for (std::size_t i = 0; i < dots.size(); ++i) {
      const Dot& d = dots[i];
      const double x = d.object ? block_x + d.x : d.x + background[0] * s, y = d.object ? block_y + d.y : d.y + background[1] * s;
      const std::array<int, 2> p = {static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))};
      if (p == last[i]) continue;
      const bool first = last[i][0] == -1000;
      last[i] = p;
      if (first || p[0] < 0 || p[1] < 0 || p[0] >= 160 || p[1] >= 120) continue;
      const bool hidden = !d.object && x >= block_x && x < block_x + side && y >= block_y && y < block_y + side;
      if (hidden) continue;
      for (int k = 0; k < 3; ++k) {
        const auto jitter = static_cast<std::int64_t>(u(rng) * 60);
        all.push_back({make_event(t + jitter + 30 * k, static_cast<std::uint16_t>(p[0]), static_cast<std::uint16_t>(p[1]), 1), d.object});
      }
    }
  }
  std::stable_sort(all.begin(), all.end(), [](const TaggedDotEvent& a, const TaggedDotEvent& b) { return a.e.t < b.e.t; });
  DotScene scene;
  for (const TaggedDotEvent& a : all) {
    scene.events.push_back(a.e);
    scene.object.push_back(a.object);
  }
  return scene;
}

// A flow-field model of 3 gyro inputs whose mean flow is (gx, gy) px/s everywhere.
void write_uniform_gyro_model(const std::string& folder, SensorGeometry g, int inputs = 3) {
  std::filesystem::create_directories(folder);
  std::vector<double> mean_x(static_cast<std::size_t>(6 * (inputs + 1)), 0.0), mean_y = mean_x;
  mean_x[0] = 1;  // input 0's constant term
  mean_y[6] = 1;  // input 1's constant term
  const nlohmann::json j = {{"format", "imd ego-motion model"},
                            {"version", 1},
                            {"kind", "flow-field"},
                            {"input_dimensions", inputs},
                            {"sensor", {{"width", g.width}, {"height", g.height}}},
                            {"input_scale", std::vector<double>(static_cast<std::size_t>(inputs), 1.0)},
                            {"mean_x", mean_x},
                            {"mean_y", mean_y},
                            {"covariance_constant", {1.0, 0.0, 1.0}},
                            {"covariance_per_speed2", {0.01, 0.0, 0.01}}};
  std::ofstream(folder + "/model.json") << j.dump(2) << "\n";
}

// A recording folder: events.imdev and imu.txt, the gyro reading (gx, gy, 0) every 5 ms.
void write_dot_recording(const std::string& folder, const EventBuffer& events, std::array<double, 2> gyro, double seconds) {
  std::filesystem::create_directories(folder);
  auto writer = open_event_writer(folder + "/events.imdev", kTimeImageSensor);
  writer->write(events);
  writer->commit();
  std::ofstream imu(folder + "/imu.txt");
  for (std::int64_t t = 0; t <= static_cast<std::int64_t>(seconds * 1e6); t += 5000) imu << t << " " << gyro[0] << " " << gyro[1] << " 0\n";
}

std::string time_image_baseline_binary() { return (std::filesystem::path(test::imd_binary()).parent_path() / "time_image_baseline").string(); }

#define IMD_REQUIRE_BASELINE()                                                                               \
  do {                                                                                                       \
    if (!std::filesystem::exists(time_image_baseline_binary()))                                                         \
      GTEST_SKIP() << time_image_baseline_binary() << " is not built (IMD_BUILD_BENCH=OFF): the command-line test not run"; \
  } while (0)

std::vector<std::uint8_t> read_time_image_labels(const std::string& path) {
  EventArrayReader<EventLabel> reader(path);
  std::vector<EventLabel> labels(reader.count());
  reader.read(labels);
  std::vector<std::uint8_t> out;
  for (const EventLabel l : labels) out.push_back(static_cast<std::uint8_t>(l));
  return out;
}

// The 10 ms windows of [t0, t1) where the box of the events labelled 1 and the box of the
// block's events overlap by an IoU of at least 0.5 (the field's window success), as a fraction.
double time_image_window_success(const DotScene& scene, const std::vector<std::uint8_t>& labels, std::int64_t t0, std::int64_t t1) {
  int windows = 0, detected = 0;
  for (std::int64_t w = t0; w < t1; w += 10'000) {
    std::array<int, 4> object = {1 << 20, 1 << 20, -1, -1}, labelled = object;
    const auto add = [](std::array<int, 4>& b, const Event& e) {
      b = {std::min(b[0], int{e.x}), std::min(b[1], int{e.y}), std::max(b[2], int{e.x}), std::max(b[3], int{e.y})};
    };
    for (std::size_t i = 0; i < scene.events.size(); ++i) {
      if (scene.events[i].t < w || scene.events[i].t >= w + 10'000) continue;
      if (scene.object[i]) add(object, scene.events[i]);
      if (labels[i]) add(labelled, scene.events[i]);
    }
    ++windows;
    if (labelled[2] < 0 || object[2] < 0) continue;
    const auto area = [](const std::array<int, 4>& b) { return std::max(0, b[2] - b[0] + 1) * std::max(0, b[3] - b[1] + 1); };
    const int both = area({std::max(object[0], labelled[0]), std::max(object[1], labelled[1]), std::min(object[2], labelled[2]),
                           std::min(object[3], labelled[3])});
    detected += static_cast<double>(both) / static_cast<double>(area(object) + area(labelled) - both) >= 0.5;
  }
  return static_cast<double>(detected) / static_cast<double>(windows);
}

// Precision and recall of `labels` against the scene's truth, over the events of [t0, t1).
std::array<double, 2> time_image_precision_recall(const DotScene& scene, const std::vector<std::uint8_t>& labels, std::int64_t t0, std::int64_t t1) {
  double tp = 0, fp = 0, object = 0;
  for (std::size_t i = 0; i < scene.events.size(); ++i) {
    if (scene.events[i].t < t0 || scene.events[i].t >= t1) continue;
    object += scene.object[i];
    tp += scene.object[i] && labels[i];
    fp += !scene.object[i] && labels[i];
  }
  return {tp + fp > 0 ? tp / (tp + fp) : 0.0, object > 0 ? tp / object : 0.0};
}

constexpr double kTimeImageSeconds = 0.5;
constexpr std::array<double, 2> kTimeImageBackground = {150, 0}, kTimeImageBlock = {100, 30};  // px/s

TEST(TimeImageSegmenter, LabelsTheBlockMovingAgainstTheCompensatedBackground) {
  const DotScene scene = dot_scene(kTimeImageBackground, kTimeImageBlock, kTimeImageSeconds);
  FlowPrediction background;
  background.mu_vx = kTimeImageBackground[0];
  background.mu_vy = kTimeImageBackground[1];
  const FlowField field = FlowField::uniform(background);
  // One image of the 120 ms around 250 ms; its middle 10 ms labelled.
  bench::TimeImageSegmenter segmenter(kTimeImageSensor, bench::TimeImageParameters{});
  const auto by_time = [](const Event& e, std::int64_t t) { return e.t < t; };
  const auto index = [&](std::int64_t t) {
    return static_cast<std::size_t>(std::lower_bound(scene.events.begin(), scene.events.end(), t, by_time) - scene.events.begin());
  };
  const std::size_t s0 = index(195'000), s1 = index(315'000), w0 = index(250'000), w1 = index(260'000);
  segmenter.build(std::span<const Event>(scene.events).subspan(s0, s1 - s0), 195'000, field);
  EXPECT_EQ(segmenter.last_blobs(), 1) << segmenter.last_candidates() << " candidate pixels";
  double tp = 0, fp = 0, object = 0;
  for (std::size_t i = w0; i < w1; ++i) {
    const bool independent = segmenter.label(i - s0) == 1;
    object += scene.object[i];
    tp += independent && scene.object[i];
    fp += independent && !scene.object[i];
  }
  ASSERT_GT(object, 100);
  EXPECT_GT(tp / object, 0.8) << "recall";
  EXPECT_GT(tp / std::max(tp + fp, 1.0), 0.7) << "precision";
  // Without the compensation (zero flow), the background smears as much as the block: no such image.
  segmenter.build(std::span<const Event>(scene.events).subspan(s0, s1 - s0), 195'000, FlowField::uniform({}));
  double fp_uncompensated = 0;
  for (std::size_t i = w0; i < w1; ++i) fp_uncompensated += segmenter.label(i - s0) == 1 && !scene.object[i];
  EXPECT_GT(fp_uncompensated, 3 * std::max(fp, 10.0));
}

TEST(TimeImageBaselineCli, LabelsTheMovingBlockOfASyntheticRecording) {
  IMD_REQUIRE_BASELINE();
  test::TempDir dir;
  const DotScene scene = dot_scene(kTimeImageBackground, kTimeImageBlock, kTimeImageSeconds);
  write_dot_recording(dir.file("rec"), scene.events, kTimeImageBackground, kTimeImageSeconds);
  write_uniform_gyro_model(dir.file("model"), kTimeImageSensor);
  const auto r = test::run_command(time_image_baseline_binary() + " " + dir.file("rec") + " --model " + dir.file("model") + " --out " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<std::uint8_t> labels = read_time_image_labels(dir.file("out/event_labels.imdarr"));
  ASSERT_EQ(labels.size(), scene.events.size());
  const auto [precision, recall] = time_image_precision_recall(scene, labels, 100'000, 400'000);
  // Away from the ends (where a span reaches past the recording): the block's events are one in
  // six; measured 0.81 precision, 0.98 recall, 0.97 of the windows detected.
  EXPECT_GT(precision, 0.7);
  EXPECT_GT(recall, 0.8);
  EXPECT_GT(time_image_window_success(scene, labels, 100'000, 400'000), 0.8);
  const auto j = nlohmann::json::parse(std::ifstream(dir.file("out/run.json")));
  EXPECT_EQ(j["events"].get<std::size_t>(), scene.events.size());
  EXPECT_EQ(j["independent_events"].get<std::size_t>(), static_cast<std::size_t>(std::count(labels.begin(), labels.end(), 1)));
  EXPECT_EQ(j["windows"].get<std::int64_t>(), scene.events.back().t / 10'000 - scene.events.front().t / 10'000 + 1);
  EXPECT_EQ(j["parameters"]["span_us"].get<int>(), 120'000);
  EXPECT_GT(j["mev_per_s"].get<double>(), 0.0);

  // The block moving with the background: nothing moves independently, hardly anything is labelled.
  const DotScene still = dot_scene(kTimeImageBackground, kTimeImageBackground, kTimeImageSeconds);
  write_dot_recording(dir.file("still"), still.events, kTimeImageBackground, kTimeImageSeconds);
  const auto s = test::run_command(time_image_baseline_binary() + " --quiet " + dir.file("still") + " --model " + dir.file("model") + " --out " + dir.file("still-out"));
  ASSERT_EQ(s.exit_code, 0) << s.output;
  const std::vector<std::uint8_t> still_labels = read_time_image_labels(dir.file("still-out/event_labels.imdarr"));
  EXPECT_LT(static_cast<double>(std::count(still_labels.begin(), still_labels.end(), 1)), 0.01 * static_cast<double>(still_labels.size()));
}

TEST(TimeImageBaselineCli, RefusesBadInputWithAMessage) {
  IMD_REQUIRE_BASELINE();
  test::TempDir dir;
  const DotScene scene = dot_scene(kTimeImageBackground, kTimeImageBlock, 0.05);
  write_dot_recording(dir.file("rec"), scene.events, kTimeImageBackground, 0.05);
  write_uniform_gyro_model(dir.file("model"), kTimeImageSensor);
  write_uniform_gyro_model(dir.file("model-2d"), kTimeImageSensor, 2);
  write_uniform_gyro_model(dir.file("model-small"), {80, 60});
  std::filesystem::create_directories(dir.file("no-velocities"));
  std::filesystem::copy_file(dir.file("rec/events.imdev"), dir.file("no-velocities/events.imdev"));
  struct Case {
    std::string arguments, message;
  };
  const std::string rec = dir.file("rec"), model = dir.file("model");
  for (const Case& c : {Case{dir.file("missing") + " --model " + model, "missing"},
                        Case{rec + " --model " + dir.file("missing-model"), "not a model folder"},
                        Case{rec + " --model " + dir.file("model-2d"), "the model in " + dir.file("model-2d") + " takes 2"},
                        Case{rec + " --model " + dir.file("model-small"), "80x60"},
                        Case{dir.file("no-velocities") + " --model " + model, "imu.txt"},
                        Case{rec + " --model " + model + " --span 5ms", "--span must be at least --window"},
                        Case{rec + " --model " + model + " --window 10parsecs", "10parsecs"},
                        Case{rec + " --model " + model + " --threshold -1", "--threshold"}}) {
    const std::string out = dir.file("out");
    const auto r = test::run_command(time_image_baseline_binary() + " " + c.arguments + " --out " + out);
    EXPECT_NE(r.exit_code, 0) << c.arguments;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.arguments << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out + "/event_labels.imdarr")) << c.arguments;
    EXPECT_FALSE(std::filesystem::exists(out + "/run.json")) << c.arguments;
  }
}

}  // namespace
}  // namespace imd
