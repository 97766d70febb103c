#include "egomotion/adaptive_window_estimator.hpp"

#include <cmath>

#include <Eigen/Dense>
#include <stdexcept>
#include <string>

namespace imd {

void AdaptiveWindowParameters::validate() const {
  if (max_window < 2 || max_window > 1000) throw std::invalid_argument("velocity estimator: the window must be within 2..1000 samples");
  if (!(noise_bound >= 0) || !std::isfinite(noise_bound)) throw std::invalid_argument("velocity estimator: the noise bound must be >= 0");
  if (order != 1 && order != 2) throw std::invalid_argument("velocity estimator: the fit's order must be 1 or 2");
}

AdaptiveWindowEstimator::AdaptiveWindowEstimator(int channels, const AdaptiveWindowParameters& parameters)
    : parameters_(parameters), history_(static_cast<std::size_t>(channels)), velocity_(static_cast<std::size_t>(channels), 0.0),
      windows_(static_cast<std::size_t>(channels), 1) {
  parameters.validate();
  if (channels < 1) throw std::invalid_argument("velocity estimator: at least one channel");
}

const std::vector<double>& AdaptiveWindowEstimator::add(std::int64_t t_us, const std::vector<double>& position) {
  if (position.size() != history_.size())
    throw std::invalid_argument("velocity estimator: " + std::to_string(position.size()) + " values where " +
                                std::to_string(history_.size()) + " channels were set up");
  if (!times_.empty() && t_us <= times_.back())
    throw std::invalid_argument("velocity estimator: time " + std::to_string(t_us) + " µs does not follow " + std::to_string(times_.back()));
  const auto window = static_cast<std::size_t>(parameters_.max_window);
  times_.push_back(t_us);
  if (times_.size() > window) times_.pop_front();
  const std::size_t n_all = times_.size();
  for (std::size_t c = 0; c < history_.size(); ++c) {
    auto& h = history_[c];
    h.push_back(position[c]);
    if (h.size() > window) h.pop_front();
    if (n_all < 2) continue;
    // Grow the window back from the newest sample; keep the velocity of the longest that fits.
    // Times are relative to the newest, in seconds, so the sums stay well conditioned and the
    // fit's first-order coefficient is the velocity at the newest sample.
    const double t_new = static_cast<double>(times_.back());
    const auto time = [&](std::size_t j) { return (static_cast<double>(times_[j]) - t_new) * 1e-6; };
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, y0 = 0, y1 = 0, y2 = 0;
    double slope = (h[n_all - 1] - h[n_all - 2]) / (-time(n_all - 2));  // two samples: the difference
    int used = 2;
    for (std::size_t n = 1; n <= n_all; ++n) {
      const std::size_t j = n_all - n;
      const double t = time(j), y = h[j];
      s0 += 1, s1 += t, s2 += t * t, s3 += t * t * t, s4 += t * t * t * t;
      y0 += y, y1 += t * y, y2 += t * t * y;
      const int fitted = parameters_.order + 1;  // points that a fit passes through exactly
      if (static_cast<int>(n) <= fitted) continue;
      Eigen::Vector3d coefficients(0, 0, 0);
      if (parameters_.order == 1) {
        const double det = s0 * s2 - s1 * s1, b = (s0 * y1 - s1 * y0) / det;
        coefficients = {(y0 - b * s1) / s0, b, 0};
      } else {
        Eigen::Matrix3d a;
        a << s0, s1, s2, s1, s2, s3, s2, s3, s4;
        coefficients = a.ldlt().solve(Eigen::Vector3d(y0, y1, y2));
      }
      bool fits = true;
      for (std::size_t i = j; i < n_all && fits; ++i) {
        const double ti = time(i);
        fits = std::abs(h[i] - (coefficients[0] + coefficients[1] * ti + coefficients[2] * ti * ti)) <= parameters_.noise_bound;
      }
      if (!fits) break;
      slope = coefficients[1];
      used = static_cast<int>(n);
    }
    velocity_[c] = slope;
    windows_[c] = used;
  }
  return velocity_;
}

}  // namespace imd
