// Precision and recall against hand-counted sweeps.

#include "eval/precision_recall.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(PrecisionRecall, SweepsTheThresholdOverHandCountedEvents) {
  // Distances, most independent first: 9 (object), 7 (object), 5 (background), 3 (object),
  // 1 (background), and one event with no prediction (NaN), left out.
  PrecisionRecall pr;
  for (const auto& [d, object] : std::vector<std::pair<double, bool>>{{5, false}, {9, true}, {1, false}, {3, true}, {7, true}})
    pr.add(d, object);
  pr.add(NAN, true);
  const PrCurve c = pr.curve();
  EXPECT_EQ(c.events, 5u);
  EXPECT_EQ(c.positives, 3u);
  ASSERT_EQ(c.steps.size(), 5u);
  // T in (7, 9): 1 labelled, 1 right; (5, 7): 2/2; (3, 5): 2/3; (1, 3): 3/4; below 1: 3/5.
  const std::vector<std::pair<double, double>> want = {{1.0, 1.0 / 3}, {1.0, 2.0 / 3}, {2.0 / 3, 2.0 / 3}, {0.75, 1.0}, {0.6, 1.0}};
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_DOUBLE_EQ(c.steps[i].first, want[i].first) << i;
    EXPECT_DOUBLE_EQ(c.steps[i].second, want[i].second) << i;
  }
  EXPECT_DOUBLE_EQ(c.average_precision, 1.0 / 3 + 1.0 / 3 + 0.75 / 3);
  EXPECT_DOUBLE_EQ(c.precision_at_recall(0.4), 1.0);   // recall 2/3 at precision 1
  EXPECT_DOUBLE_EQ(c.precision_at_recall(0.7), 0.75);
  EXPECT_DOUBLE_EQ(c.precision_at_recall(1.01), 0.0);
  // Thresholds sit between neighbouring distances; the first point labels nothing.
  EXPECT_EQ(c.points.front().labelled, 0u);
  EXPECT_DOUBLE_EQ(c.points[1].threshold, 8.0);
  EXPECT_EQ(c.points.back().labelled, 5u);
}

TEST(PrecisionRecall, TiedDistancesChangeLabelTogether) {
  PrecisionRecall pr;
  pr.add(2, true);
  pr.add(2, false);
  pr.add(1, true);
  const PrCurve c = pr.curve();
  ASSERT_EQ(c.steps.size(), 2u);
  EXPECT_DOUBLE_EQ(c.steps[0].first, 0.5);
  EXPECT_DOUBLE_EQ(c.steps[0].second, 0.5);
}

}  // namespace
}  // namespace imd
