// The line fit: exact on exact lines, and no velocity (never NaN) for degenerate clusters.

#include "tracking/line_fit.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(LineFit, RecoversTheVelocityOfPointsOnALine) {
  for (const double scale : {1e3, 1e4, 1e5}) {
    LineFit fit(scale);
    for (int i = 0; i < 40; ++i) {
      const double t = i * 0.01;  // 10 ms apart
      fit.add(100 + 80 * t, 50 - 30 * t, static_cast<std::int64_t>(i * 10000));
    }
    const auto v = fit.velocity();
    ASSERT_TRUE(v);
    EXPECT_NEAR(v->vx, 80, 1e-3) << scale;
    EXPECT_NEAR(v->vy, -30, 1e-3) << scale;
  }
}

TEST(LineFit, RemovingPointsLeavesTheFitOfTheRest) {
  LineFit fit(1e4);
  fit.add(0, 0, 0);      // an outlier, then removed
  fit.add(90, 90, 1000);
  for (int i = 0; i < 20; ++i) fit.add(10 + i, 20, 10000 + i * 10000);  // 100 px/s along x
  fit.remove(0, 0, 0);
  fit.remove(90, 90, 1000);
  EXPECT_EQ(fit.count(), 20);
  const auto v = fit.velocity();
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->vx, 100, 1e-3);
  EXPECT_NEAR(v->vy, 0, 1e-3);
}

TEST(LineFit, DegenerateClustersHaveNoVelocity) {
  LineFit one(1e4);
  one.add(5, 5, 100);
  EXPECT_FALSE(one.velocity());  // one event
  LineFit instant(1e4);
  for (int i = 0; i < 10; ++i) instant.add(i, 2 * i, 100);
  EXPECT_FALSE(instant.velocity());  // no time span: a line within one instant
  LineFit pixel(1e4);
  for (int i = 0; i < 10; ++i) pixel.add(7, 9, i * 1000);
  EXPECT_FALSE(pixel.velocity());  // one pixel: a line along t alone
  LineFit empty(1e4);
  EXPECT_FALSE(empty.velocity());
}

}  // namespace
}  // namespace imd
