// The normal flow of a straight edge sweeping the sensor, against its closed form: speed and
// direction of the motion across the edge, for edges at several angles and speeds; within a
// burst of events at one pixel, only the first is fitted.

#include "objects/normal_flow.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

namespace imd {
namespace {

// A straight edge with unit normal (cos a, sin a) moving along it at `speed` px/s: pixel (x, y)
// fires when the edge reaches its centre, at t = (x cos a + y sin a) / speed. Returns the flow of
// the event at the centre of a 40×40 sensor, fed all events up to it in time order.
std::optional<NormalFlow> flow_of_sweep(double angle, double speed, const std::vector<Event>& lone = {},
                                        const NormalFlowParameters& parameters = {}) {
  const SensorGeometry g{40, 40};
  NormalFlowEstimator estimator(g, parameters);
  struct Timed {
    std::int64_t t;
    int x, y;
  };
  std::vector<Timed> fired;
  const double c = std::cos(angle), s = std::sin(angle);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      fired.push_back({static_cast<std::int64_t>(std::llround(1e6 * ((x - 20) * c + (y - 20) * s) / speed)) + 1'000'000, x, y});
  for (const Event& l : lone) fired.push_back({l.t, l.x, l.y});
  std::stable_sort(fired.begin(), fired.end(), [](const Timed& a, const Timed& b) { return a.t < b.t; });
  std::optional<NormalFlow> centre;
  for (const Timed& f : fired) {
    NormalFlow n;
    const bool known = estimator.update(make_event(f.t, static_cast<std::uint16_t>(f.x), static_cast<std::uint16_t>(f.y), 1), n);
    if (f.x == 20 && f.y == 20 && known) centre = n;
  }
  return centre;
}

TEST(NormalFlow, AStraightEdgeGivesItsSpeedAndDirection) {
  for (const double angle : {0.0, 0.5, 1.2, 2.0, 3.5, -0.8})
    for (const double speed : {40.0, 150.0, 600.0}) {
      const std::optional<NormalFlow> n = flow_of_sweep(angle, speed);
      ASSERT_TRUE(n) << "angle " << angle << " speed " << speed;
      EXPECT_NEAR(n->speed, speed, 0.02 * speed) << "angle " << angle;
      EXPECT_NEAR(n->nx, std::cos(angle), 0.02) << "angle " << angle << " speed " << speed;
      EXPECT_NEAR(n->ny, std::sin(angle), 0.02) << "angle " << angle << " speed " << speed;
    }
}

TEST(NormalFlow, AnEventThatFiresAloneStaysOutOfTheSurface) {
  // Background activity 2 px ahead of the centre, 25–30 ms before the edge (at 100 px/s)
  // reaches the centre: inside the fit's 60 ms span and its 5×5 neighbourhood, but none of
  // their neighbours fired within 30 ms, so the centre's flow is the clean edge's, exactly; let
  // into the surface (no neighbour asked for), they bend the plane.
  const std::vector<Event> lone = {make_event(970'000, 22, 18, 1), make_event(975'000, 22, 22, 1)};
  const std::optional<NormalFlow> clean = flow_of_sweep(0.0, 100.0);
  const std::optional<NormalFlow> noisy = flow_of_sweep(0.0, 100.0, lone);
  ASSERT_TRUE(clean);
  ASSERT_TRUE(noisy);
  EXPECT_EQ(noisy->speed, clean->speed);
  EXPECT_EQ(noisy->nx, clean->nx);
  EXPECT_EQ(noisy->ny, clean->ny);
  NormalFlowParameters unfiltered;
  unfiltered.min_neighbours = 0;
  const std::optional<NormalFlow> spoiled = flow_of_sweep(0.0, 100.0, lone, unfiltered);
  EXPECT_TRUE(!spoiled || spoiled->speed != clean->speed);
}

TEST(NormalFlow, TooFewRecentNeighboursGiveNone) {
  // At 10 px/s the neighbours one pixel behind fired 100 ms ago, beyond the 60 ms span: only
  // the edge's own column is recent, a line, not a plane.
  EXPECT_FALSE(flow_of_sweep(0.0, 10.0));
}

TEST(NormalFlow, OnlyABurstsFirstEventIsFitted) {
  const SensorGeometry g{10, 10};
  NormalFlowEstimator estimator(g, {});
  // A vertical edge moving right at 100 px/s (a column every 10 ms), each pixel firing a burst
  // of three events 2 ms apart.
  std::optional<NormalFlow> first;
  for (int x = 0; x < 10; ++x)
    for (int k = 0; k < 3; ++k)
      for (int y = 0; y < 10; ++y) {
        NormalFlow n;
        const bool known = estimator.update(make_event(10'000 * x + 2'000 * k, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1), n);
        if (x == 5 && y == 5 && k == 0 && known) first = n;
        if (k > 0) {
          EXPECT_FALSE(known) << "x " << x << " burst event " << k;
        }
      }
  ASSERT_TRUE(first);
  EXPECT_NEAR(first->speed, 100, 2);
  EXPECT_NEAR(first->nx, 1, 0.02);
}

TEST(NormalFlow, ImpossibleParametersAreRefused) {
  NormalFlowParameters p;
  p.min_points = 2;
  EXPECT_THROW(NormalFlowEstimator({10, 10}, p), std::invalid_argument);
  p = {};
  p.span_s = 0;
  EXPECT_THROW(NormalFlowEstimator({10, 10}, p), std::invalid_argument);
  EXPECT_THROW(NormalFlowEstimator({0, 10}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace imd
