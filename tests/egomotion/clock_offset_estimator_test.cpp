// The clock offset estimator on events whose rate is exactly proportional to a known speed
// profile, against a log of that speed on a clock shifted by a known amount: the shift comes
// back to a tenth of a millisecond; a log without motion and a periodic one are refused.

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "egomotion/clock_offset_estimator.hpp"

namespace imd {
namespace {

using Speed = std::function<double(double)>;  // °/s at t (s)

// Events at the times where the integral of k·speed crosses each whole number: a rate of
// exactly k events per degree turned.
EventBuffer events_following(const Speed& speed, double seconds, double k) {
  EventBuffer events;
  double integral = 0;
  for (std::int64_t us = 0; us < static_cast<std::int64_t>(seconds * 1e6); ++us) {
    const double before = integral;
    integral += k * speed(static_cast<double>(us) * 1e-6) * 1e-6;
    for (auto n = static_cast<std::int64_t>(std::floor(before)) + 1; static_cast<double>(n) <= integral; ++n)
      events.push_back(make_event(us, 0, 0, 1));
  }
  return events;
}

// The speed sampled each millisecond of true time, stamped on a clock `offset_us` behind: log
// time + offset = event time. One gyro axis turns; the others rest.
std::vector<VelocitySample> log_of(const Speed& speed, double seconds, std::int64_t offset_us) {
  std::vector<VelocitySample> log;
  for (std::int64_t ms = -300; ms <= static_cast<std::int64_t>(seconds * 1000) + 300; ++ms)
    log.push_back({ms * 1000 - offset_us, {speed(static_cast<double>(ms) * 1e-3), 0.0, 0.0}});
  return log;
}

ClockOffset align(const Speed& speed, double seconds, std::int64_t offset_us, const ClockOffsetOptions& options = {}) {
  ClockOffsetEstimator estimator(options);
  const EventBuffer events = events_following(speed, seconds, 2000);
  estimator.add_events(events);
  return estimator.estimate(log_of(speed, seconds, offset_us));
}

// Gaze shifts of different sizes and lengths at irregular times over a slow drift.
double bumps(double t) {
  const auto bump = [&](double at, double width, double height) { return height * std::exp(-0.5 * std::pow((t - at) / width, 2)); };
  return 2 + bump(0.3, 0.04, 40) + bump(0.72, 0.08, 25) + bump(1.1, 0.05, 60) + bump(1.62, 0.06, 30);
}

TEST(ClockOffsetEstimator, RecoversAKnownShiftToATenthOfAMillisecond) {
  for (const std::int64_t offset : {-123450, -37400, 0, 55300, 200000}) {
    const ClockOffset r = align(bumps, 2.0, offset);
    EXPECT_TRUE(r.refusal.empty()) << r.refusal;
    EXPECT_NEAR(r.offset_us, static_cast<double>(offset), 100) << offset;
    EXPECT_GT(r.peak_correlation, 0.99) << offset;
    EXPECT_LT(r.uncertainty_us, 1000) << offset;
    EXPECT_EQ(r.block_offsets_us.size(), 8u);
    EXPECT_EQ(r.lags_us.size(), 501u);  // ±500 ms in 2 ms bins
  }
}

TEST(ClockOffsetEstimator, RefusesALogWithoutMotion) {
  const ClockOffset r = align([](double) { return 10.0; }, 1.0, 0);
  EXPECT_NE(r.refusal.find("no motion to align with"), std::string::npos) << r.refusal;
}

TEST(ClockOffsetEstimator, RefusesAPeriodicMotionAsAmbiguous) {
  // A 5 Hz swing: every 200 ms the curves match again, within the ±500 ms searched.
  const ClockOffset r = align([](double t) { return 20 + 15 * std::sin(2 * M_PI * 5 * t); }, 2.0, 30000);
  EXPECT_NE(r.refusal.find("ambiguous"), std::string::npos) << r.refusal;
  // Searched within less than half the period, the same recording has one answer.
  ClockOffsetOptions narrow;
  narrow.search_us = 90000;
  const ClockOffset n = align([](double t) { return 20 + 15 * std::sin(2 * M_PI * 5 * t); }, 2.0, 30000, narrow);
  EXPECT_TRUE(n.refusal.empty()) << n.refusal;
  EXPECT_NEAR(n.offset_us, 30000, 100);
}

TEST(ClockOffsetEstimator, RefusesALogOnAnotherClockAltogether) {
  // 5 s apart, beyond the ±500 ms searched: the message gives both spans.
  const ClockOffset r = align(bumps, 2.0, -5000000);
  EXPECT_NE(r.refusal.find("do not overlap"), std::string::npos) << r.refusal;
  EXPECT_NE(r.refusal.find("the log (4700000 to 7300000 us)"), std::string::npos) << r.refusal;
}

TEST(ClockOffsetEstimator, RefusesImpossibleOptions) {
  ClockOffsetOptions o;
  o.bin_us = 0;
  EXPECT_THROW(ClockOffsetEstimator{o}, std::invalid_argument);
  o = {};
  o.search_us = 500;  // under one bin
  EXPECT_THROW(ClockOffsetEstimator{o}, std::invalid_argument);
  o = {};
  o.blocks = 1;
  EXPECT_THROW(ClockOffsetEstimator{o}, std::invalid_argument);
}

}  // namespace
}  // namespace imd
