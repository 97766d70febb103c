// Corner quality against hand-counted cases.

#include "eval/corner_quality.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

CornerEvent at(int x, int y, bool corner) { return {make_event(0, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1), 0, corner}; }

TEST(CornerQualityMeter, CountsEventsNearTrueCornersAndDetectedTracks) {
  CornerQualityMeter meter(SensorGeometry{64, 48}, 2.0, 2);
  const std::vector<TrueCorner> truth = {{0, 10.5, 10.5}, {1, 40.0, 30.0}};
  // Frame 0: a corner event on corner 0's pixel, a corner event 3 px away, a plain event near corner 1.
  meter.add_frame(truth, std::vector<CornerEvent>{at(10, 10, true), at(13, 10, true), at(40, 30, false)});
  // Frame 1: nothing; frame 2 (a new window): corner 1 alone, with a corner event 1.4 px off.
  meter.add_frame(truth, {});
  meter.add_frame({{1, 40.0, 30.0}}, std::vector<CornerEvent>{at(40, 28, true)});
  const CornerQuality q = meter.result(1);
  EXPECT_EQ(q.events, 4u);
  EXPECT_EQ(q.corner_events, 3u);
  EXPECT_DOUBLE_EQ(q.corner_events_near, 2.0 / 3.0);  // (10,10) and (40,28), whose centre is 1.58 px off
  EXPECT_DOUBLE_EQ(q.events_near, 3.0 / 4.0);
  EXPECT_EQ(q.tracks, 2u);
  EXPECT_DOUBLE_EQ(q.tracks_detected, 1.0);
  // Windows: corner 0 in window 0 (detected), corner 1 in windows 0 (not) and 1 (detected).
  EXPECT_DOUBLE_EQ(q.windows_detected, 2.0 / 3.0);
  EXPECT_EQ(meter.result(3).tracks, 1u);  // only corner 1 was seen in three frames
}

TEST(CornerQualityMeter, RejectsImpossibleSettings) {
  EXPECT_THROW(CornerQualityMeter(SensorGeometry{64, 48}, 0.0), std::invalid_argument);
  EXPECT_THROW(CornerQualityMeter(SensorGeometry{64, 48}, 2.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace imd
