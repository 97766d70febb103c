// The adaptive-window velocity estimator on known signals, sampled like the iCub's encoders
// (100 Hz, 0.01° steps, noise), against the analytic derivative and a finite difference.

#include "egomotion/adaptive_window_estimator.hpp"

#include <cmath>
#include <functional>
#include <random>
#include <utility>

#include <gtest/gtest.h>

namespace imd {
namespace {

struct Errors {
  double estimator_rms, difference_rms;
};

Errors errors_on(const std::function<double(double)>& position, const std::function<double(double)>& velocity, std::uint64_t seed,
                 int order = 2) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.005);
  AdaptiveWindowEstimator estimator(1, AdaptiveWindowParameters{.order = order});
  double se = 0, sd = 0, previous = 0;
  int n = 0;
  for (int k = 0; k < 600; ++k) {
    const double t = k * 0.01;
    const double measured = std::round((position(t) + noise(rng)) / 0.01) * 0.01;  // quantised to the encoder's step
    const double v = estimator.add(static_cast<std::int64_t>(std::llround(t * 1e6)), {measured})[0];
    if (k >= 20) {
      se += (v - velocity(t)) * (v - velocity(t));
      const double fd = (measured - previous) / 0.01;
      sd += (fd - velocity(t)) * (fd - velocity(t));
      ++n;
    }
    previous = measured;
  }
  return {std::sqrt(se / n), std::sqrt(sd / n)};
}

// Measured beside these tests (RMS, °/s, one seed): 10° at 0.2 Hz: order 2 about 0.1, order 1
// about 0.7, finite difference about 0.85; at 0.5 Hz (up to 31°/s): 0.7, 1.8 and 0.9; 5° at 0.1 Hz:
// order 1 about 0.14.
TEST(AdaptiveWindowEstimator, BeatsAFiniteDifferenceOnSines) {
  const auto sine = [](double amplitude, double hz) {
    const double w = 2 * M_PI * hz;
    return std::pair{std::function<double(double)>([=](double t) { return amplitude * std::sin(w * t); }),
                     std::function<double(double)>([=](double t) { return amplitude * w * std::cos(w * t); })};
  };
  const auto [p1, v1] = sine(10, 0.2);
  const Errors head = errors_on(p1, v1, 1);
  EXPECT_LT(head.estimator_rms, 0.3 * head.difference_rms) << head.estimator_rms << " vs " << head.difference_rms;
  const auto [p2, v2] = sine(10, 0.5);
  const Errors fast = errors_on(p2, v2, 2);
  EXPECT_LT(fast.estimator_rms, fast.difference_rms) << fast.estimator_rms << " vs " << fast.difference_rms;
  // First order: a clear win while the signal is slow, a lag when it accelerates.
  const auto [p3, v3] = sine(5, 0.1);
  const Errors slow = errors_on(p3, v3, 3, 1);
  EXPECT_LT(slow.estimator_rms, 0.3 * slow.difference_rms) << slow.estimator_rms << " vs " << slow.difference_rms;
  EXPECT_GT(errors_on(p2, v2, 2, 1).estimator_rms, fast.estimator_rms);
}

TEST(AdaptiveWindowEstimator, BeatsAFiniteDifferenceOnACubic) {
  const Errors e = errors_on([](double t) { return 0.5 * t * t * t - 3 * t * t + 4 * t; }, [](double t) { return 1.5 * t * t - 6 * t + 4; }, 4);
  EXPECT_LT(e.estimator_rms, 0.3 * e.difference_rms) << e.estimator_rms << " vs " << e.difference_rms;
}

TEST(AdaptiveWindowEstimator, ExactOnARampWithTheLongestWindow) {
  AdaptiveWindowEstimator estimator(2, AdaptiveWindowParameters{.max_window = 20, .noise_bound = 1e-9});
  std::vector<double> v;
  for (int k = 0; k < 30; ++k) v = estimator.add(k * 10000, {1.5 * k * 0.01, -3.0});
  EXPECT_NEAR(v[0], 1.5, 1e-9);
  EXPECT_NEAR(v[1], 0.0, 1e-9);
  EXPECT_EQ(estimator.windows()[0], 20);
}

TEST(AdaptiveWindowEstimator, RejectsTimeGoingBackAndWrongSizes) {
  AdaptiveWindowEstimator estimator(2, AdaptiveWindowParameters{});
  estimator.add(1000, {0, 0});
  EXPECT_THROW(estimator.add(1000, {0, 0}), std::invalid_argument);
  EXPECT_THROW(estimator.add(2000, {0}), std::invalid_argument);
  EXPECT_THROW(AdaptiveWindowEstimator(2, AdaptiveWindowParameters{.max_window = 1}), std::invalid_argument);
}

}  // namespace
}  // namespace imd
