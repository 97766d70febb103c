// Quantiles by rank, against values worked by hand.

#include "eval/quantile.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(Quantile, TakesTheElementAtRankFloorOfQTimesNMinusOne) {
  EXPECT_EQ(quantile(std::vector<int>{5, 1, 3, 2, 4}, 0.5), 3.0);
  EXPECT_EQ(quantile(std::vector<int>{5, 1, 3, 2, 4}, 0.0), 1.0);
  EXPECT_EQ(quantile(std::vector<int>{5, 1, 3, 2, 4}, 1.0), 5.0);
  std::vector<double> hundred;
  for (int i = 100; i >= 1; --i) hundred.push_back(i);
  EXPECT_EQ(quantile(hundred, 0.99), 99.0);  // rank floor(0.99 x 99) = 98: the 99th smallest
  EXPECT_EQ(quantile(std::vector<float>{}, 0.5), 0.0);
}

}  // namespace
}  // namespace imd
