// The span-averaged velocity against closed forms: steps, ramps, spans before the first sample,
// and the horizon.

#include "egomotion/velocity_history.hpp"

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(VelocityHistory, AverageOverAStepIsTheTimeWeightedMean) {
  VelocityHistory h;
  h.push({0, {10, -4}});
  h.push({100000, {30, 0}});  // a step at 0.1 s
  // [50, 150] ms: half at 10, half at 30 → 20; -2 for the second value.
  auto a = h.average(50000, 150000);
  EXPECT_DOUBLE_EQ(a[0], 20);
  EXPECT_DOUBLE_EQ(a[1], -2);
  // [75, 175] ms: a quarter at 10, three quarters at 30 → 25.
  a = h.average(75000, 175000);
  EXPECT_DOUBLE_EQ(a[0], 25);
  // Wholly after the newest sample, or of zero length: the sample in effect.
  EXPECT_DOUBLE_EQ(h.average(200000, 300000)[0], 30);
  EXPECT_DOUBLE_EQ(h.average(60000, 60000)[0], 10);
  // Before the first sample the first holds.
  EXPECT_DOUBLE_EQ(h.average(-50000, 50000)[0], 10);
}

TEST(VelocityHistory, AverageOverARampIsItsMidpointValue) {
  // A ramp v(t) = 2 + 40·t sampled every 10 ms and held: over a span of whole samples the mean is
  // the mean of the held values, (v(a) + v(b − 10 ms)) / 2 for a span [a, b].
  VelocityHistory h;
  for (int i = 0; i <= 100; ++i) h.push({i * 10000, {2 + 40 * (i * 0.01)}});
  for (const auto& [a, b] : {std::pair{0, 10}, std::pair{20, 50}, std::pair{33, 90}}) {
    const double expected = (2 + 40 * (a * 0.01) + 2 + 40 * ((b - 1) * 0.01)) / 2;
    EXPECT_NEAR(h.average(a * 10000, b * 10000)[0], expected, 1e-9) << a << ".." << b;
  }
}

TEST(VelocityHistory, KeepsItsHorizonAndRefusesDisorder) {
  VelocityHistory h(0.5);
  for (int i = 0; i <= 200; ++i) h.push({i * 10000, {static_cast<double>(i)}});
  EXPECT_LE(h.size(), 52u);  // 0.5 s of 10 ms samples, and the one in effect at the horizon
  EXPECT_DOUBLE_EQ(h.average(1600000, 1700000)[0], 164.5);  // samples 160..169 held 10 ms each: exact within the horizon
  EXPECT_THROW(h.push({5, {1.0}}), std::invalid_argument);
  EXPECT_THROW(h.push({3000000, {1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(VelocityHistory(0), std::invalid_argument);
  EXPECT_THROW(VelocityHistory().average(0, 1), std::logic_error);
}

}  // namespace
}  // namespace imd
