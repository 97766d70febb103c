#include "sim/event_generator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace imd::sim {

EventGenerator::EventGenerator(int width, int height, const PixelParameters& p, std::uint64_t seed)
    : width_(width), height_(height), parameters_(p), rng_(seed), hot_rng_(seed ^ 0x9e3779b97f4a7c15ull) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("sensor size must be positive");
  if (!(p.contrast_on > 0) || !(p.contrast_off > 0) || !(p.contrast_sigma >= 0) || !(p.refractory_us >= 0) ||
      !(p.noise_rate_hz >= 0))
    throw std::invalid_argument("contrast thresholds must be positive; mismatch, refractory period and noise rate not negative");
  if (!(p.hot_pixel_fraction >= 0 && p.hot_pixel_fraction <= 1) || !(p.hot_rate_min_hz >= 0) || !(p.hot_rate_max_hz >= p.hot_rate_min_hz))
    throw std::invalid_argument("hot pixels: fraction within [0, 1], 0 <= min rate <= max rate");
  if (!(p.flicker.depth >= 0 && p.flicker.depth < 1) || !(p.flicker.frequency_hz > 0) || p.flicker.width < 0 || p.flicker.height < 0)
    throw std::invalid_argument("flicker: depth within [0, 1), frequency > 0, size not negative");
  const std::size_t n = static_cast<std::size_t>(width) * height;
  contrast_on_.resize(n);
  contrast_off_.resize(n);
  std::normal_distribution<double> on(p.contrast_on, p.contrast_sigma), off(p.contrast_off, p.contrast_sigma);
  // Mismatch never takes a threshold below a quarter of its nominal value.
  for (std::size_t i = 0; i < n; ++i) {
    contrast_on_[i] = static_cast<float>(std::max(on(rng_), p.contrast_on / 4));
    contrast_off_[i] = static_cast<float>(std::max(off(rng_), p.contrast_off / 4));
  }
  last_event_us_.assign(n, -std::numeric_limits<double>::infinity());
  if (p.hot_pixel_fraction > 0) {
    const auto count = static_cast<std::size_t>(std::llround(p.hot_pixel_fraction * static_cast<double>(n)));
    std::vector<std::int32_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<std::int32_t>(i);
    for (std::size_t k = 0; k < count; ++k)  // a partial Fisher–Yates shuffle
      std::swap(all[k], all[k + std::uniform_int_distribution<std::size_t>(0, n - 1 - k)(hot_rng_)]);
    all.resize(count);
    std::sort(all.begin(), all.end());
    std::uniform_real_distribution<double> rate(p.hot_rate_min_hz, p.hot_rate_max_hz);
    for (const std::int32_t pixel : all) {
      hot_.push_back({pixel, rate(hot_rng_)});
      hot_rate_sum_ += hot_.back().rate_hz;
    }
  }
}

double EventGenerator::flicker_log(double t_us) const {
  const FlickerParameters& f = parameters_.flicker;
  return std::log1p(f.depth * std::cos(2 * M_PI * f.frequency_hz * t_us * 1e-6));
}

bool EventGenerator::in_flicker(std::size_t pixel) const {
  const FlickerParameters& f = parameters_.flicker;
  const auto x = static_cast<int>(pixel % static_cast<std::size_t>(width_)), y = static_cast<int>(pixel / static_cast<std::size_t>(width_));
  return x >= f.x && x < f.x + f.width && y >= f.y && y < f.y + f.height;
}

void EventGenerator::start(const std::vector<float>& log_intensity) {
  previous_ = log_intensity;
  reference_.assign(log_intensity.begin(), log_intensity.end());
  if (parameters_.flicker.active())
    for (std::size_t i = 0; i < reference_.size(); ++i)
      if (in_flicker(i)) reference_[i] += flicker_log(0);
}

void EventGenerator::step(const std::vector<float>& now, double t0, double t1, std::vector<PixelEvent>& out) {
  const std::size_t first = out.size();
  const double dt = t1 - t0;
  const double refractory = parameters_.refractory_us;
  const bool flicker = parameters_.flicker.active();
  for (std::size_t i = 0; i < now.size(); ++i) {
    if (flicker && in_flicker(i)) continue;  // below, with the lamp
    const double l0 = previous_[i], l1 = now[i];
    double& ref = reference_[i];
    const double on = contrast_on_[i], off = contrast_off_[i];
    if (l1 - ref < on && ref - l1 < off) continue;
    const double slope = dt / (l1 - l0);
    while (l1 - ref >= on || ref - l1 >= off) {
      const bool up = l1 > ref;
      ref += up ? on : -off;
      const double t = t0 + (ref - l0) * slope;
      if (t - last_event_us_[i] < refractory) continue;  // blind: the crossing is lost
      last_event_us_[i] = t;
      out.push_back({t, static_cast<std::int32_t>(i), static_cast<std::uint8_t>(up ? 1 : 0), EventSource::scene});
    }
  }
  if (flicker) {
    // The lamp's pixels see the scene's log intensity (linear between frames) plus the lamp's
    // factor, followed in pieces of a 32nd of its period, linear within each.
    const FlickerParameters& f = parameters_.flicker;
    const double piece = 1e6 / f.frequency_hz / 32;
    const int pieces = std::max(1, static_cast<int>(std::ceil(dt / piece)));
    std::vector<double> lamp(static_cast<std::size_t>(pieces) + 1);
    for (int k = 0; k <= pieces; ++k) lamp[static_cast<std::size_t>(k)] = flicker_log(t0 + dt * k / pieces);
    for (int y = std::max(0, f.y); y < std::min(height_, f.y + f.height); ++y)
      for (int x = std::max(0, f.x); x < std::min(width_, f.x + f.width); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
        double& ref = reference_[i];
        const double on = contrast_on_[i], off = contrast_off_[i];
        for (int k = 0; k < pieces; ++k) {
          const double ta = t0 + dt * k / pieces, tb = t0 + dt * (k + 1) / pieces;
          const double l0 = previous_[i], change = static_cast<double>(now[i]) - l0;
          const double la = l0 + change * k / pieces + lamp[static_cast<std::size_t>(k)];
          const double lb = l0 + change * (k + 1) / pieces + lamp[static_cast<std::size_t>(k) + 1];
          if (lb - ref < on && ref - lb < off) continue;
          const double slope = (tb - ta) / (lb - la);
          while (lb - ref >= on || ref - lb >= off) {
            const bool up = lb > ref;
            ref += up ? on : -off;
            const double t = ta + (ref - la) * slope;
            if (t - last_event_us_[i] < refractory) continue;
            last_event_us_[i] = t;
            out.push_back({t, static_cast<std::int32_t>(i), static_cast<std::uint8_t>(up ? 1 : 0), EventSource::flicker});
          }
        }
      }
  }
  // Background activity: a Poisson process over all pixels.
  const double expected = parameters_.noise_rate_hz * static_cast<double>(now.size()) * dt * 1e-6;
  if (expected > 0) {
    const auto count = std::poisson_distribution<long>(expected)(rng_);
    std::uniform_int_distribution<std::int32_t> pixel(0, static_cast<std::int32_t>(now.size()) - 1);
    std::uniform_real_distribution<double> when(t0, t1);
    for (long k = 0; k < count; ++k)
      out.push_back({when(rng_), pixel(rng_), static_cast<std::uint8_t>(rng_() & 1), EventSource::noise});
  }
  // Hot pixels: each a Poisson process of its own rate (their sum drawn at once, each event
  // given to a hot pixel in proportion to its rate).
  if (!hot_.empty() && hot_rate_sum_ > 0) {
    const auto count = std::poisson_distribution<long>(hot_rate_sum_ * dt * 1e-6)(hot_rng_);
    std::uniform_real_distribution<double> when(t0, t1), share(0, hot_rate_sum_);
    std::vector<double> cumulative(hot_.size());
    double sum = 0;
    for (std::size_t k = 0; k < hot_.size(); ++k) cumulative[k] = sum += hot_[k].rate_hz;
    for (long k = 0; k < count; ++k) {
      const auto it = std::upper_bound(cumulative.begin(), cumulative.end(), share(hot_rng_));
      const std::size_t h = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative.begin()), hot_.size() - 1);
      out.push_back({when(hot_rng_), hot_[h].pixel, static_cast<std::uint8_t>(hot_rng_() & 1), EventSource::hot_pixel});
    }
  }
  std::stable_sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                   [](const PixelEvent& a, const PixelEvent& b) { return a.t_us < b.t_us; });
  previous_ = now;
}

}  // namespace imd::sim
