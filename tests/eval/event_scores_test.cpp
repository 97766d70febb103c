// Per-event precision, recall, F1 and IoU on a handful of labels with hand-computed answers.

#include "eval/event_scores.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(EventScores, HandCountedConfusion) {
  EventScores s;
  // truth, label: TP TP FN FN FP TN
  const bool cases[][2] = {{true, true}, {true, true}, {true, false}, {true, false}, {false, true}, {false, false}};
  for (const auto& c : cases) s.add(c[0], c[1]);
  EXPECT_EQ(s.events, 6u);
  EXPECT_EQ(s.positives, 4u);
  EXPECT_EQ(s.labelled, 3u);
  EXPECT_EQ(s.true_positives, 2u);
  EXPECT_EQ(s.false_positives(), 1u);
  EXPECT_EQ(s.false_negatives(), 2u);
  EXPECT_DOUBLE_EQ(s.precision(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  EXPECT_DOUBLE_EQ(s.f1(), 4.0 / 7.0);  // 2 TP / (2 TP + FP + FN)
  EXPECT_DOUBLE_EQ(s.iou(), 2.0 / 5.0);  // TP / (TP + FP + FN)
}

TEST(EventScores, NothingToScoreIsZeroNotNaN) {
  EventScores s;
  s.add(false, false);
  EXPECT_EQ(s.precision(), 0.0);
  EXPECT_EQ(s.recall(), 0.0);
  EXPECT_EQ(s.f1(), 0.0);
  EXPECT_EQ(s.iou(), 0.0);
  s.add(true, true);
  EXPECT_EQ(s.precision(), 1.0);
  EXPECT_EQ(s.f1(), 1.0);
  EXPECT_EQ(s.iou(), 1.0);
}

}  // namespace
}  // namespace imd
