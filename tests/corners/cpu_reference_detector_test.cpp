// The corner stage's specification against closed-form cases.

#include "corners/cpu_reference_detector.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "corners/harris_score.hpp"

namespace imd {
namespace {

TEST(HarrisTables, KernelsAndWeightsAreTheDesignsIntegers) {
  const HarrisTables t = HarrisTables::from(HarrisParameters{});
  const int smooth[5] = {1, 4, 6, 4, 1}, derivative[5] = {1, 2, 0, -2, -1};
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) {
      EXPECT_EQ(t.kernel_x[static_cast<std::size_t>(r * 5 + c)], smooth[r] * derivative[c]);
      EXPECT_EQ(t.kernel_y[static_cast<std::size_t>(r * 5 + c)], derivative[r] * smooth[c]);
    }
  EXPECT_EQ(t.kernel_max, 12);
  EXPECT_EQ(t.response_side, 7);
  std::int64_t sum = 0;
  for (const auto w : t.weights) sum += w;
  EXPECT_NEAR(static_cast<double>(sum), static_cast<double>(kWeightScale), 49 / 2.0) << "49 weights, each rounded";
  EXPECT_GT(t.weights[3 * 7 + 3], t.weights[0]) << "the centre weighs most";
  EXPECT_EQ(t.k_numerator, 400);
  EXPECT_THROW(HarrisTables::from(HarrisParameters{.radius = 1}), std::invalid_argument);
  EXPECT_THROW(HarrisTables::from(HarrisParameters{.window_events = 200}), std::invalid_argument);
  EXPECT_THROW(HarrisTables::from(HarrisParameters{.sobel_size = 4}), std::invalid_argument);
  EXPECT_THROW(HarrisTables::from(HarrisParameters{.sobel_size = 7}), std::invalid_argument) << "its score would overflow int64";
  EXPECT_NO_THROW(HarrisTables::from(HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3}));
}

TEST(HarrisScore, AStraightBandScoresBelowZeroAndAnLAboveThreshold) {
  const HarrisTables t = HarrisTables::from(HarrisParameters{});
  std::vector<std::uint8_t> band(121, 0), corner(121, 0);
  for (int r = 0; r < 11; ++r) band[static_cast<std::size_t>(r * 11 + 5)] = band[static_cast<std::size_t>(r * 11 + 6)] = 1;
  // One-dimensional structure: det M = 0, so S = −k_num · trace².
  const std::int64_t s = harris_score(band.data(), t);
  EXPECT_LT(s, 0);
  // A one-pixel L is a corner (S > 0); the three-pixel L a window of q = 36 newest pixels makes
  // at a moving corner clears the authors' threshold.
  for (int i = 5; i < 11; ++i) corner[static_cast<std::size_t>(5 * 11 + i)] = corner[static_cast<std::size_t>(i * 11 + 5)] = 1;
  EXPECT_GT(harris_score(corner.data(), t), 0);
  for (int i = 5; i < 11; ++i)
    for (int k = 5; k < 8; ++k) corner[static_cast<std::size_t>(k * 11 + i)] = corner[static_cast<std::size_t>(i * 11 + k)] = 1;
  EXPECT_GT(harris_score(corner.data(), t), t.threshold);
}

// Events of a quadrant {x >= v, y >= v} growing towards the top-left one pixel per step: each
// step fires the new row and column, the L whose vertex is (v, v).
EventBuffer growing_quadrant(int size, int start, int steps) {
  EventBuffer events;
  std::int64_t t = 0;
  for (int k = 0; k < steps; ++k) {
    const int v = start - k;
    for (int i = size - 10; i >= v; --i) {
      events.push_back(make_event(t++, static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(v), 1));
      if (i != v) events.push_back(make_event(t++, static_cast<std::uint16_t>(v), static_cast<std::uint16_t>(i), 1));
    }
    t += 1000;
  }
  return events;
}

TEST(CpuReferenceDetector, AMovingLCornerFiresAtItsVertexAndNotAlongItsArms) {
  const int size = 120;
  CpuReferenceDetector d({size, size}, HarrisParameters{});
  std::vector<CornerEvent> out;
  const EventBuffer events = growing_quadrant(size, 90, 40);
  d.process(events, out);
  ASSERT_EQ(out.size(), events.size());
  std::size_t near_vertex = 0, corners_near = 0, corners_far = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const Event& e = out[i].event;
    if (i < 4 * size) continue;  // let the surface fill first
    const int v = std::min(e.x, e.y);  // the step's vertex
    const int along = std::max(e.x, e.y) - v;
    if (along <= 2) {
      ++near_vertex;
      corners_near += out[i].corner;
    } else if (along > 12 && std::max(e.x, e.y) < size - 18) {
      corners_far += out[i].corner;
    }
  }
  EXPECT_GT(corners_near, near_vertex / 2) << "most events at the vertex are corners";
  EXPECT_EQ(corners_far, 0u) << "no corners along the straight arms";
}

TEST(CpuReferenceDetector, AMovingStraightEdgeGivesNoCornersAwayFromTheBorder) {
  const int w = 100, h = 80;
  CpuReferenceDetector d({w, h}, HarrisParameters{});
  EventBuffer events;
  std::int64_t t = 0;
  for (int x = 10; x < 90; ++x) {  // a vertical edge sweeping right, pixel by pixel, top to bottom
    for (int y = 0; y < h; ++y) events.push_back(make_event(t++, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 0));
    t += 500;
  }
  std::vector<CornerEvent> out;
  d.process(events, out);
  std::size_t interior = 0, corners = 0;
  for (const CornerEvent& c : out)
    if (c.event.y > 10 && c.event.y < h - 11 && c.event.x > 20) {
      ++interior;
      corners += c.corner;
    }
  EXPECT_GT(interior, 3000u);
  EXPECT_EQ(corners, 0u);
}

TEST(CpuReferenceDetector, TheWindowIsClippedAtTheBorderLikeZeroPadding) {
  // The same pattern of events at the sensor's top-left corner and in the middle of an
  // otherwise empty sensor: clipping the window must score exactly like pixels that never fired.
  const auto pattern = [](int ox, int oy) {
    EventBuffer e;
    std::int64_t t = 0;
    for (int i = 0; i < 6; ++i) e.push_back(make_event(t++, static_cast<std::uint16_t>(ox + i), static_cast<std::uint16_t>(oy), 1));
    for (int i = 1; i < 6; ++i) e.push_back(make_event(t++, static_cast<std::uint16_t>(ox), static_cast<std::uint16_t>(oy + i), 1));
    e.push_back(make_event(t++, static_cast<std::uint16_t>(ox + 1), static_cast<std::uint16_t>(oy + 1), 0));
    return e;
  };
  CpuReferenceDetector border({64, 64}, HarrisParameters{}), middle({64, 64}, HarrisParameters{});
  std::vector<CornerEvent> at_border, in_middle;
  border.process(pattern(0, 0), at_border);
  middle.process(pattern(30, 30), in_middle);
  ASSERT_EQ(at_border.size(), in_middle.size());
  for (std::size_t i = 0; i < at_border.size(); ++i) EXPECT_EQ(at_border[i].score, in_middle[i].score) << i;
  // And the last event's patch, built by hand: the window is centred on that event at
  // (ox+1, oy+1), and all 12 events are among its q = 36 newest.
  std::vector<std::uint8_t> patch(121, 0);
  for (int i = 0; i < 6; ++i) patch[static_cast<std::size_t>(4 * 11 + 4 + i)] = 1;
  for (int i = 1; i < 6; ++i) patch[static_cast<std::size_t>((4 + i) * 11 + 4)] = 1;
  patch[5 * 11 + 5] = 1;
  EXPECT_EQ(in_middle.back().score, harris_score(patch.data(), HarrisTables::from(HarrisParameters{})));
}

TEST(CpuReferenceDetector, OnlyTheQNewestPixelsFormThePatchAndPolaritiesCanBeSplit) {
  HarrisParameters p;
  p.window_events = 3;
  CpuReferenceDetector d({32, 32}, p);
  std::vector<CornerEvent> out;
  // Five events in a row; the last one's patch holds only the three newest pixels.
  EventBuffer row;
  for (int i = 0; i < 5; ++i) row.push_back(make_event(i, static_cast<std::uint16_t>(10 + i), 10, 1));
  d.process(row, out);
  std::vector<std::uint8_t> patch(121, 0);
  for (int i = 2; i < 5; ++i) patch[static_cast<std::size_t>(5 * 11 + 5 + i - 4)] = 1;
  EXPECT_EQ(out.back().score, harris_score(patch.data(), d.tables()));
  // Split polarity: an OFF event does not see the ON surface.
  p.split_polarity = true;
  CpuReferenceDetector split({32, 32}, p);
  std::vector<CornerEvent> split_out;
  EventBuffer mixed = row;
  mixed.push_back(make_event(9, 15, 10, 0));
  split.process(mixed, split_out);
  std::vector<std::uint8_t> alone(121, 0);
  alone[5 * 11 + 5] = 1;
  EXPECT_EQ(split_out.back().score, harris_score(alone.data(), split.tables()));
}

}  // namespace
}  // namespace imd
