// The object stage on a synthetic scene whose truth is known by construction: oblique stripes
// sweeping right at the predicted ego-motion flow everywhere, except inside a square that moves
// left with stripes of its own. Its events are labelled independent and given one track, which
// is confirmed with the square's box and velocity; without independent flow events nothing is
// confirmed; the labels do not depend on how the events are cut into calls.

#include "objects/object_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace imd {
namespace {

constexpr int kWidth = 128, kHeight = 96;
constexpr double kBackgroundVx = 40, kObjectVx = -60;  // px/s
constexpr int kStripe = 6;                               // px between edges

struct Scene {
  std::vector<CornerEvent> events;
  std::vector<bool> object;           // per event, by construction
  std::vector<bool> boundary;         // within 2 px of the square's edge: either surface's
  std::vector<LabelledEvent> labels;  // independent flow events: one object event in 40
};

// The square's left edge at time t (s); it is 32 px wide and high, from row 32.
double square_left(double t) { return 90 + kObjectVx * t; }
bool in_square(double x, double y, double t) { return x >= square_left(t) && x < square_left(t) + 32 && y >= 32 && y < 64; }

// A pixel fires when an edge crosses its centre: edges sit at multiples of kStripe in the frame
// of the surface it sees (the background, or the square's own stripes).
Scene make_scene(double seconds) {
  Scene s;
  const double dt = 1e-4;
  std::vector<long> phase(static_cast<std::size_t>(kWidth * kHeight), 0);
  std::vector<std::uint8_t> inside(phase.size(), 0);
  std::size_t object_events = 0;
  for (int step = 0; step * dt < seconds; ++step) {
    const double t = step * dt;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const std::size_t i = static_cast<std::size_t>(y * kWidth + x);
        const bool obj = in_square(x + 0.5, y + 0.5, t);
        // Oblique stripes, so that the pixels an edge crosses in a period spread over the surface.
        const double u = obj ? x + 0.5 - 0.7 * (y + 0.5) - kObjectVx * t : x + 0.5 + 0.4 * (y + 0.5) - kBackgroundVx * t;
        const long p = static_cast<long>(std::floor(u / kStripe));
        if (step > 0 && (p != phase[i] || obj != (inside[i] != 0))) {
          CornerEvent c;
          c.event = make_event(static_cast<std::int64_t>(std::llround(t * 1e6)), static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                               static_cast<std::uint8_t>(p > phase[i]));
          if (obj && ++object_events % 40 == 0) {
            c.corner = true;
            LabelledEvent l;
            l.flow.event = c.event;
            l.flow.vx = static_cast<float>(kObjectVx);
            l.independent = 1;
            s.labels.push_back(l);
          }
          s.events.push_back(c);
          s.object.push_back(obj);
          const double left = square_left(t);
          s.boundary.push_back(y >= 30 && y < 66 && x + 0.5 >= left - 2 && x + 0.5 < left + 34 &&
                               !(y >= 34 && y < 62 && x + 0.5 >= left + 2 && x + 0.5 < left + 30));
        }
        phase[i] = p;
        inside[i] = obj;
      }
  }
  return s;
}

ObjectSegmenter segmenter() {
  ObjectSegmenter o({kWidth, kHeight}, {});
  FlowField f = FlowField::uniform({kBackgroundVx, 0, 25, 0, 25});
  o.set_prediction(f);
  return o;
}

TEST(ObjectSegmenter, TheMovingSquareIsOneConfirmedTrackWithItsBoxAndVelocity) {
  const Scene scene = make_scene(0.6);
  ObjectSegmenter o = segmenter();
  std::vector<SegmentedEvent> out;
  std::vector<ObjectTrack> rows;
  o.process(scene.events, scene.labels, out, rows);
  o.finish(out, rows);
  ASSERT_EQ(out.size(), scene.events.size());
  // After the first 0.1 s (support and confirmation take their time), away from the square's
  // edge (where events are caused by both surfaces).
  std::size_t tp = 0, fp = 0, fn = 0;
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < out.size(); ++i) {
    ASSERT_EQ(out[i].event, scene.events[i].event);
    EXPECT_EQ(out[i].independent != 0, out[i].object != ObjectId::none);
    if (out[i].event.t < 100'000 || scene.boundary[i]) continue;
    tp += out[i].independent && scene.object[i];
    fp += out[i].independent && !scene.object[i];
    fn += !out[i].independent && scene.object[i];
    if (out[i].independent) ids.insert(static_cast<std::uint32_t>(out[i].object));
  }
  const double precision = static_cast<double>(tp) / static_cast<double>(tp + fp), recall = static_cast<double>(tp) / static_cast<double>(tp + fn);
  EXPECT_GT(precision, 0.8);
  EXPECT_GT(recall, 0.8);
  EXPECT_EQ(ids.size(), 1u);
  // Its rows: confirmed, the square's box (IoU >= 0.5) and velocity.
  std::size_t confirmed = 0, matched = 0;
  for (const ObjectTrack& r : rows) {
    if (r.state != TrackState::confirmed || r.t < 150'000 || r.t > 590'000) continue;  // whole periods within the scene
    ++confirmed;
    EXPECT_EQ(r.id, *ids.begin());
    const double t = 1e-6 * static_cast<double>(r.t);
    const double x0 = square_left(t), x1 = x0 + 31;
    const double iw = std::min<double>(x1, r.x_max) - std::max<double>(x0, r.x_min) + 1, ih = std::min(63, r.y_max) - std::max(32, r.y_min) + 1;
    const double inter = std::max(0.0, iw) * std::max(0.0, ih);
    const double iou = inter / (32.0 * 32 + (r.x_max - r.x_min + 1) * (r.y_max - r.y_min + 1) - inter);
    matched += iou >= 0.5;
    EXPECT_GE(iou, 0.5) << "at " << r.t << ": " << r.x_min << " " << r.y_min << " " << r.x_max << " " << r.y_max << " square from " << x0;
    EXPECT_NEAR(r.vx, kObjectVx, 15) << "at " << r.t;
    EXPECT_NEAR(r.vy, 0, 15) << "at " << r.t;
  }
  EXPECT_GE(confirmed, 40u);  // 0.45 s of 10 ms periods
  EXPECT_GE(matched, confirmed * 9 / 10);
}

TEST(ObjectSegmenter, NoTrackIsConfirmedWithoutIndependentFlowEvents) {
  const Scene scene = make_scene(0.3);
  ObjectSegmenter o = segmenter();
  std::vector<SegmentedEvent> out;
  std::vector<ObjectTrack> rows;
  o.process(scene.events, {}, out, rows);
  o.finish(out, rows);
  ASSERT_EQ(out.size(), scene.events.size());
  for (const SegmentedEvent& s : out) ASSERT_EQ(s.independent, 0);
  for (const ObjectTrack& r : rows) EXPECT_NE(r.state, TrackState::confirmed);
  EXPECT_GT(o.statistics().evidence_events, 0u);  // the square did look independent
}

TEST(ObjectSegmenter, LabelsDoNotDependOnHowTheEventsAreCut) {
  const Scene scene = make_scene(0.3);
  ObjectSegmenter whole = segmenter(), pieces = segmenter();
  std::vector<SegmentedEvent> a, b;
  std::vector<ObjectTrack> rows_a, rows_b;
  whole.process(scene.events, scene.labels, a, rows_a);
  whole.finish(a, rows_a);
  std::size_t label = 0;
  for (std::size_t i = 0; i < scene.events.size(); i += 777) {
    const auto part = std::span<const CornerEvent>(scene.events).subspan(i, std::min<std::size_t>(777, scene.events.size() - i));
    std::size_t n = 0;
    for (const CornerEvent& c : part)
      if (label + n < scene.labels.size() && c.corner && scene.labels[label + n].flow.event == c.event) ++n;
    pieces.process(part, std::span<const LabelledEvent>(scene.labels).subspan(label, n), b, rows_b);
    label += n;
  }
  pieces.finish(b, rows_b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(rows_a, rows_b);
}

TEST(ObjectParameters, PixelSizesFollowTheSensorsWidthUnlessGiven) {
  const ObjectParameters p;
  for (const auto& [width, k] : std::vector<std::pair<std::uint32_t, int>>{{240, 1}, {304, 1}, {346, 1}, {455, 1}, {640, 2}, {1280, 4}}) {
    const ObjectParameters s = p.scaled_to({width, 240});
    EXPECT_EQ(s.cell_px, 8 * k) << width;
    EXPECT_EQ(s.gate_px, 8 * k) << width;
    EXPECT_EQ(s.max_growth_px_s, 200.0 * k) << width;
    EXPECT_EQ(s.window_s, p.window_s);  // nothing else moves
  }
  const ObjectParameters given = p.scaled_to({1280, 720}, {.cell = true, .gate = false, .growth = true});
  EXPECT_EQ(given.cell_px, 8);
  EXPECT_EQ(given.gate_px, 32);
  EXPECT_EQ(given.max_growth_px_s, 200.0);
}

TEST(ObjectSegmenter, ImpossibleParametersAreRefused) {
  ObjectParameters p;
  p.cell_px = 0;
  EXPECT_THROW(ObjectSegmenter({10, 10}, p), std::invalid_argument);
  p = {};
  p.min_fraction = 1.5;
  EXPECT_THROW(ObjectSegmenter({10, 10}, p), std::invalid_argument);
  p = {};
  p.bin_s = 0.1;
  p.window_s = 0.05;
  EXPECT_THROW(ObjectSegmenter({10, 10}, p), std::invalid_argument);
}

}  // namespace
}  // namespace imd
