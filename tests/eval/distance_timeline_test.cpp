// Mean distances per time bin, background and object apart.

#include "eval/distance_timeline.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(DistanceTimeline, MeansPerBinLeaveOutInfiniteDistances) {
  DistanceTimeline timeline(50000);
  timeline.add(120000, 1.0, false);
  timeline.add(130000, 3.0, false);
  timeline.add(140000, 6.0, true);
  timeline.add(145000, std::numeric_limits<double>::infinity(), true);
  timeline.add(260000, 2.0, true);
  const auto& bins = timeline.bins();
  ASSERT_EQ(bins.size(), 4u);  // 100–150, 150–200, 200–250, 250–300 ms
  EXPECT_EQ(bins[0].t_start, 100000);
  EXPECT_DOUBLE_EQ(bins[0].background_mean(), 2.0);
  EXPECT_EQ(bins[0].object, 1u);
  EXPECT_DOUBLE_EQ(bins[0].object_mean(), 6.0);
  EXPECT_EQ(bins[1].background + bins[1].object, 0u);
  EXPECT_DOUBLE_EQ(bins[3].object_mean(), 2.0);
  EXPECT_THROW(timeline.add(90000, 1.0, false), std::invalid_argument);
}

}  // namespace
}  // namespace imd
