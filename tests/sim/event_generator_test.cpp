// The pixel model against closed-form event counts and times.

#include "sim/event_generator.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace imd::sim {
namespace {

PixelParameters ideal(double contrast) {
  PixelParameters p;
  p.contrast_on = p.contrast_off = contrast;
  p.contrast_sigma = 0;
  p.refractory_us = 0;
  p.noise_rate_hz = 0;
  return p;
}

TEST(EventGenerator, ALinearRampFiresAtEveryThresholdCrossing) {
  EventGenerator g(1, 1, ideal(0.2), 1);
  g.start({0.0f});
  std::vector<PixelEvent> events;
  // log I rises by 0.9 over one second, in 10 frames, then falls back by 0.9.
  for (int k = 1; k <= 10; ++k) g.step({0.09f * static_cast<float>(k)}, (k - 1) * 1e5, k * 1e5, events);
  for (int k = 1; k <= 10; ++k) g.step({0.9f - 0.09f * static_cast<float>(k)}, 1e6 + (k - 1) * 1e5, 1e6 + k * 1e5, events);
  ASSERT_EQ(events.size(), 8u);  // 4 ON at 0.2, 0.4, 0.6, 0.8; 4 OFF at 0.6, 0.4, 0.2, 0.0
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(events[k].p, 1);
    EXPECT_NEAR(events[k].t_us, 0.2 * (k + 1) / 0.9 * 1e6, 1.0);
    EXPECT_EQ(events[4 + k].p, 0);
    // Falling from 0.9: crossings of 0.6, 0.4, 0.2, 0.0 (reference 0.8 minus multiples of 0.2).
    EXPECT_NEAR(events[4 + k].t_us, 1e6 + (0.9 - (0.6 - 0.2 * k)) / 0.9 * 1e6, 1.0);
  }
}

TEST(EventGenerator, AMovingEdgeGivesContrastOverThresholdEventsPerPixelAtTheCoverageTimes) {
  // An anti-aliased bright edge moves right across a row of 20 pixels at 300 px/s: pixel i is
  // covered by c = clamp(x_edge − i, 0, 1), intensity I = I_d + (I_b − I_d) c. With a contrast
  // log(I_b / I_d) = 1.1 and threshold 0.2, each pixel fires 5 ON events, the k-th when
  // log I = log I_d + 0.2 k, i.e. at coverage c_k = (I_d e^{0.2k} − I_d)/(I_b − I_d).
  const int width = 20;
  const double dark = 0.1, bright = dark * std::exp(1.1), speed = 300, x0 = 2.0;
  const auto frame = [&](double t_us) {
    std::vector<float> log_i(width);
    const double edge = x0 + speed * t_us * 1e-6;
    for (int i = 0; i < width; ++i) {
      const double c = std::clamp(edge - i, 0.0, 1.0);
      log_i[static_cast<std::size_t>(i)] = static_cast<float>(std::log(dark + (bright - dark) * c));
    }
    return log_i;
  };
  EventGenerator g(width, 1, ideal(0.2), 1);
  g.start(frame(0));
  std::vector<PixelEvent> events;
  const double step_us = 500;  // the edge moves 0.15 px a frame
  for (double t = 0; t < 60000; t += step_us) g.step(frame(t + step_us), t, t + step_us, events);
  std::vector<std::vector<double>> per_pixel(width);
  for (const auto& e : events) {
    EXPECT_EQ(e.p, 1);
    per_pixel[static_cast<std::size_t>(e.pixel)].push_back(e.t_us);
  }
  for (int i = 3; i < 16; ++i) {  // pixels the edge crosses completely in 60 ms
    ASSERT_EQ(per_pixel[static_cast<std::size_t>(i)].size(), 5u) << "pixel " << i;
    for (int k = 1; k <= 5; ++k) {
      const double c = (dark * std::exp(0.2 * k) - dark) / (bright - dark);
      const double expected_us = (i + c - x0) / speed * 1e6;
      // Linear interpolation of log I within one 500 µs frame: within a fraction of a frame.
      EXPECT_NEAR(per_pixel[static_cast<std::size_t>(i)][static_cast<std::size_t>(k - 1)], expected_us, 60.0)
          << "pixel " << i << " event " << k;
    }
  }
}

TEST(EventGenerator, RefractoryPeriodDropsCrossingsTooSoonAfterAnEvent) {
  PixelParameters p = ideal(0.1);
  p.refractory_us = 1000;
  EventGenerator g(1, 1, p, 1);
  g.start({0.0f});
  std::vector<PixelEvent> events;
  g.step({0.55f}, 0, 500, events);  // five crossings within 500 µs: only the first survives
  ASSERT_EQ(events.size(), 1u);
  g.step({0.66f}, 500, 2000, events);  // the next crossing (0.6) comes after the refractory period
  ASSERT_EQ(events.size(), 2u);
  EXPECT_GT(events[1].t_us - events[0].t_us, 1000);
}

TEST(EventGenerator, BackgroundActivityHasThePoissonRateAndMismatchSpreadsThresholds) {
  PixelParameters p = ideal(0.2);
  p.noise_rate_hz = 10;
  p.contrast_sigma = 0.03;
  const int w = 100, h = 100;
  EventGenerator g(w, h, p, 7);
  const std::vector<float> flat(static_cast<std::size_t>(w) * h, 0.0f);
  g.start(flat);
  std::vector<PixelEvent> events;
  for (int k = 0; k < 100; ++k) g.step(flat, k * 1e4, (k + 1) * 1e4, events);
  // 10,000 pixels x 10 Hz x 1 s = 100,000 expected (standard deviation 316).
  EXPECT_NEAR(static_cast<double>(events.size()), 1e5, 1500);
  for (std::size_t i = 1; i < events.size(); ++i) ASSERT_LE(events[i - 1].t_us, events[i].t_us + 1e4) << "sorted per step";
  // A step of 0.2 everywhere: pixels whose threshold came out above 0.2 stay silent.
  EventGenerator m(w, h, ideal(0.2), 3);
  PixelParameters spread = ideal(0.2);
  spread.contrast_sigma = 0.03;
  EventGenerator s(w, h, spread, 3);
  std::vector<float> up(flat.size(), 0.2f);
  std::vector<PixelEvent> exact, mismatched;
  m.start(flat);
  s.start(flat);
  m.step(std::vector<float>(flat.size(), 0.2001f), 0, 1000, exact);
  s.step(up, 0, 1000, mismatched);
  EXPECT_EQ(exact.size(), flat.size());
  EXPECT_NEAR(static_cast<double>(mismatched.size()) / static_cast<double>(flat.size()), 0.5, 0.05);
}

TEST(EventGenerator, HotPixelsFireAtTheirRatesBesideTheBackgroundActivitysRate) {
  PixelParameters p = ideal(0.2);
  p.noise_rate_hz = 2;
  p.hot_pixel_fraction = 0.01;
  p.hot_rate_min_hz = 100;
  p.hot_rate_max_hz = 1000;
  const int w = 100, h = 100;
  EventGenerator g(w, h, p, 11);
  ASSERT_EQ(g.hot_pixels().size(), 100u);
  const std::vector<float> flat(static_cast<std::size_t>(w) * h, 0.0f);
  g.start(flat);
  std::vector<PixelEvent> events;
  for (int k = 0; k < 100; ++k) g.step(flat, k * 1e4, (k + 1) * 1e4, events);  // 1 s
  std::vector<int> hot_count(flat.size(), 0);
  std::size_t noise = 0, on = 0, hot = 0;
  for (const PixelEvent& e : events) {
    ASSERT_NE(e.source, EventSource::scene) << "a flat scene fires nothing";
    ASSERT_NE(e.source, EventSource::flicker);
    if (e.source == EventSource::noise) ++noise;
    if (e.source != EventSource::hot_pixel) continue;
    ++hot_count[static_cast<std::size_t>(e.pixel)];
    ++hot;
    on += e.p;
  }
  // Background activity: 10,000 pixels x 2 Hz x 1 s = 20,000 (standard deviation 141).
  EXPECT_NEAR(static_cast<double>(noise), 2e4, 600);
  // Each hot pixel's count is Poisson with its rate (within 5 standard deviations), none elsewhere.
  double rate_sum = 0;
  for (const HotPixel& hp : g.hot_pixels()) {
    EXPECT_GE(hp.rate_hz, 100);
    EXPECT_LE(hp.rate_hz, 1000);
    rate_sum += hp.rate_hz;
    EXPECT_NEAR(hot_count[static_cast<std::size_t>(hp.pixel)], hp.rate_hz, 5 * std::sqrt(hp.rate_hz)) << "pixel " << hp.pixel;
    hot_count[static_cast<std::size_t>(hp.pixel)] = 0;
  }
  for (const int c : hot_count) ASSERT_EQ(c, 0) << "only hot pixels fire hot";
  EXPECT_NEAR(static_cast<double>(hot), rate_sum, 4 * std::sqrt(rate_sum));
  EXPECT_NEAR(static_cast<double>(on) / static_cast<double>(hot), 0.5, 0.02) << "random polarity";
}

TEST(EventGenerator, AFlickeringRectangleFiresOnAndOffOncePerLampPeriod) {
  for (const double frequency : {100.0, 120.0}) {
    PixelParameters p = ideal(0.2);
    p.contrast_sigma = 0.02;
    p.refractory_us = 100;
    p.flicker = {frequency, 0.2, 5, 5, 10, 10};
    const int w = 40, h = 30;
    EventGenerator g(w, h, p, 5);
    // A slowly brightening scene: frames every 20 ms, two lamp periods apart.
    const auto frame = [&](int k) { return std::vector<float>(static_cast<std::size_t>(w) * h, 0.002f * static_cast<float>(k)); };
    g.start(frame(0));
    std::vector<PixelEvent> events;
    for (int k = 0; k < 50; ++k) g.step(frame(k + 1), k * 2e4, (k + 1) * 2e4, events);  // 1 s
    // ON events in 0.25 ms bins: over 2-15 ms lags, their autocorrelation peaks at the lamp's period.
    std::vector<double> bins(4000, 0.0);
    std::size_t on = 0, flickered = 0;
    for (const PixelEvent& e : events) {
      const int x = e.pixel % w, y = e.pixel / w;
      const bool inside = x >= 5 && x < 15 && y >= 5 && y < 15;
      ASSERT_EQ(inside, e.source == EventSource::flicker) << "the rectangle's events are the lamp's";
      if (!inside) continue;
      ++flickered;
      if (e.p == 0) continue;
      ++on;
      bins[std::min<std::size_t>(static_cast<std::size_t>(e.t_us / 250), bins.size() - 1)] += 1;
    }
    const double mean = static_cast<double>(on) / static_cast<double>(bins.size());
    std::size_t best = 0;
    double best_r = -1e18;
    for (std::size_t lag = 8; lag <= 60; ++lag) {
      double r = 0;
      for (std::size_t b = 0; b + lag < bins.size(); ++b) r += (bins[b] - mean) * (bins[b + lag] - mean);
      if (r > best_r) best_r = r, best = lag;
    }
    EXPECT_NEAR(static_cast<double>(best) * 0.25, 1000 / frequency, 0.3) << frequency << " Hz";
    // 20 % depth swings log intensity by 0.41: one or two crossings of 0.2 each way per period
    // (a pixel whose ON threshold is well above its OFF one may settle at fewer).
    const double on_per_pixel = static_cast<double>(on) / 100;
    EXPECT_GT(on_per_pixel, 0.75 * frequency) << frequency << " Hz";
    EXPECT_LT(on_per_pixel, 2.1 * frequency) << frequency << " Hz";
    EXPECT_NEAR(static_cast<double>(flickered - on), static_cast<double>(on), 0.1 * static_cast<double>(on)) << "as many OFF";
  }
}

TEST(EventGenerator, RejectsImpossibleParameters) {
  PixelParameters p = ideal(0.2);
  p.contrast_on = 0;
  EXPECT_THROW(EventGenerator(10, 10, p, 1), std::invalid_argument);
  EXPECT_THROW(EventGenerator(0, 10, ideal(0.2), 1), std::invalid_argument);
  PixelParameters hot = ideal(0.2);
  hot.hot_pixel_fraction = 0.1;
  hot.hot_rate_min_hz = 500, hot.hot_rate_max_hz = 100;
  EXPECT_THROW(EventGenerator(10, 10, hot, 1), std::invalid_argument);
  PixelParameters lamp = ideal(0.2);
  lamp.flicker = {100, 1.0, 0, 0, 5, 5};
  EXPECT_THROW(EventGenerator(10, 10, lamp, 1), std::invalid_argument);
}

}  // namespace
}  // namespace imd::sim
