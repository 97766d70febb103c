#include "egomotion/velocity_history.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imd {

VelocityHistory::VelocityHistory(double horizon_s) : horizon_us_(std::llround(horizon_s * 1e6)) {
  if (!(horizon_s > 0) || !std::isfinite(horizon_s)) throw std::invalid_argument("velocity history: the horizon must be positive seconds");
}

void VelocityHistory::push(const VelocitySample& s) {
  if (!samples_.empty()) {
    const Entry& last = samples_.back();
    if (s.t < last.t) throw std::invalid_argument("velocity history: samples out of time order");
    if (s.v.size() != last.v.size()) throw std::invalid_argument("velocity history: samples of different widths");
    if (s.t == last.t) {
      samples_.back().v = s.v;
      return;
    }
  }
  Entry e{s.t, s.v, std::vector<double>(s.v.size(), 0.0)};
  if (!samples_.empty()) {
    const Entry& last = samples_.back();
    const double d = static_cast<double>(s.t - last.t);
    for (std::size_t i = 0; i < e.integral.size(); ++i) e.integral[i] = last.integral[i] + last.v[i] * d;
  }
  samples_.push_back(std::move(e));
  // Keep the oldest sample in effect at the horizon, so spans up to it stay exact.
  while (samples_.size() > 1 && samples_[1].t <= s.t - horizon_us_) samples_.pop_front();
}

std::size_t VelocityHistory::index_at(std::int64_t t) const {
  const auto it = std::upper_bound(samples_.begin(), samples_.end(), t, [](std::int64_t time, const Entry& e) { return time < e.t; });
  return it == samples_.begin() ? 0 : static_cast<std::size_t>(it - samples_.begin()) - 1;
}

const std::vector<double>& VelocityHistory::at(std::int64_t t) const { return samples_[index_at(t)].v; }

std::vector<double> VelocityHistory::integral_at(std::int64_t t) const {
  const Entry& e = samples_[index_at(t)];
  std::vector<double> r = e.integral;
  const double d = static_cast<double>(t - e.t);  // negative before the first sample: it holds there too
  for (std::size_t i = 0; i < r.size(); ++i) r[i] += e.v[i] * d;
  return r;
}

std::vector<double> VelocityHistory::average(std::int64_t t0, std::int64_t t1) const {
  if (samples_.empty()) throw std::logic_error("velocity history: no sample yet");
  if (t1 <= t0) return at(t1);
  std::vector<double> a = integral_at(t1);
  const std::vector<double> b = integral_at(t0);
  const double d = static_cast<double>(t1 - t0);
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = (a[i] - b[i]) / d;
  return a;
}

}  // namespace imd
