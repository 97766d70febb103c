#include "sim/event_generator.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace imd::sim {

EventGenerator::EventGenerator(int width, int height, const PixelParameters& p, std::uint64_t seed)
    : width_(width), height_(height), parameters_(p), rng_(seed) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("sensor size must be positive");
  if (!(p.contrast_on > 0) || !(p.contrast_off > 0) || !(p.contrast_sigma >= 0) || !(p.refractory_us >= 0) ||
      !(p.noise_rate_hz >= 0))
    throw std::invalid_argument("contrast thresholds must be positive; mismatch, refractory period and noise rate not negative");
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
}

void EventGenerator::start(const std::vector<float>& log_intensity) {
  previous_ = log_intensity;
  reference_.assign(log_intensity.begin(), log_intensity.end());
}

void EventGenerator::step(const std::vector<float>& now, double t0, double t1, std::vector<PixelEvent>& out) {
  const std::size_t first = out.size();
  const double dt = t1 - t0;
  const double refractory = parameters_.refractory_us;
  for (std::size_t i = 0; i < now.size(); ++i) {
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
      out.push_back({t, static_cast<std::int32_t>(i), static_cast<std::uint8_t>(up ? 1 : 0), false});
    }
  }
  // Background activity: a Poisson process over all pixels.
  const double expected = parameters_.noise_rate_hz * static_cast<double>(now.size()) * dt * 1e-6;
  if (expected > 0) {
    const auto count = std::poisson_distribution<long>(expected)(rng_);
    std::uniform_int_distribution<std::int32_t> pixel(0, static_cast<std::int32_t>(now.size()) - 1);
    std::uniform_real_distribution<double> when(t0, t1);
    for (long k = 0; k < count; ++k)
      out.push_back({when(rng_), pixel(rng_), static_cast<std::uint8_t>(rng_() & 1), true});
  }
  std::stable_sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
                   [](const PixelEvent& a, const PixelEvent& b) { return a.t_us < b.t_us; });
  previous_ = now;
}

}  // namespace imd::sim
