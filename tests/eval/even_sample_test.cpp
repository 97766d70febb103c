// An evenly spread, bounded subset of a stream.

#include "eval/even_sample.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(EvenSample, KeepsEveryItemUntilFullThenAnEvenStride) {
  EvenSample<int> few(10);
  for (int i = 0; i < 15; ++i) few.add(i);
  EXPECT_EQ(few.items().size(), 15u);
  EvenSample<int> many(10);
  for (int i = 0; i < 1000; ++i) many.add(i);
  const std::vector<int>& kept = many.items();
  ASSERT_GE(kept.size(), 10u);
  ASSERT_LT(kept.size(), 20u);
  const int stride = kept[1] - kept[0];
  for (std::size_t i = 0; i < kept.size(); ++i) EXPECT_EQ(kept[i], static_cast<int>(i) * stride);
  EXPECT_GT(kept.back() + 2 * stride, 999);  // spread over the whole stream
  EXPECT_EQ(many.seen(), 1000u);
}

}  // namespace
}  // namespace imd
