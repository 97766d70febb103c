// Box IoU and detection rate per window, on hand-made events with known answers.

#include "eval/window_detection.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(WindowDetection, IntersectionOverUnionOfPixelBoxes) {
  const PixelBox a{0, 0, 9, 9}, b{5, 0, 14, 9}, far{20, 20, 21, 21};
  EXPECT_DOUBLE_EQ(intersection_over_union(a, a), 1.0);
  EXPECT_DOUBLE_EQ(intersection_over_union(a, b), 50.0 / 150.0);  // 5 x 10 shared of 10x10 + 10x10 - 50
  EXPECT_DOUBLE_EQ(intersection_over_union(a, far), 0.0);
  EXPECT_DOUBLE_EQ(intersection_over_union(a, PixelBox{}), 0.0);
}

TEST(WindowDetection, ScoresWindowsWithTheObjectAndCountsFalseAlarmsElsewhere) {
  WindowDetection w(10000);
  // Window 0: object at (10..19, 10..19), detection the same box: IoU 1.
  w.add_event(1000, 10, 10, true);
  w.add_event(2000, 19, 19, true);
  w.add_event(2500, 50, 50, false);
  w.add_independent(3000, 10, 10);
  w.add_independent(3500, 19, 19);
  // Window 1: object (10..19 x 10..19), detection (15..24 x 10..19): IoU 50 / 150, not detected.
  w.add_event(11000, 10, 10, true);
  w.add_event(12000, 19, 19, true);
  w.add_independent(13000, 15, 10);
  w.add_independent(14000, 24, 19);
  // Window 2: no object, a detection: a false alarm. Window 3: object, nothing detected.
  w.add_event(21000, 40, 40, false);
  w.add_independent(22000, 40, 40);
  w.add_event(31000, 5, 5, true);
  const WindowDetectionSummary s = w.summary();
  EXPECT_EQ(s.windows, 4u);
  EXPECT_EQ(s.object_windows, 3u);
  EXPECT_EQ(s.detected_windows, 1u);
  EXPECT_EQ(s.false_alarm_windows, 1u);
  EXPECT_DOUBLE_EQ(s.mean_iou, (1.0 + 50.0 / 150.0 + 0.0) / 3.0);
  EXPECT_DOUBLE_EQ(s.detection_rate, 1.0 / 3.0);
  EXPECT_EQ(w.windows()[1].t_start, 10000);
  EXPECT_THROW(WindowDetection(0), std::invalid_argument);
}

}  // namespace
}  // namespace imd
