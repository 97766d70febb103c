#include "egomotion/clock_offset_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace imd {

void ClockOffsetOptions::validate() const {
  if (bin_us < 1 || bin_us > 100000) throw std::invalid_argument("clock offset: the bin must be within 1 us .. 100 ms");
  if (search_us < bin_us || search_us > 3600LL * 1000000) throw std::invalid_argument("clock offset: the search window must be within one bin .. 1 h");
  if (search_us / bin_us > 1000000) throw std::invalid_argument("clock offset: at most a million bins each way (a wider bin or a narrower window)");
  if (highpass_us < 0) throw std::invalid_argument("clock offset: the high-pass window must not be negative");
  if (blocks < 2 || blocks > 1000) throw std::invalid_argument("clock offset: the jackknife's blocks must be within 2..1000");
  if (!(min_correlation >= 0 && min_correlation < 1)) throw std::invalid_argument("clock offset: the least peak correlation must be within [0, 1)");
  if (!(max_second_peak > 0 && max_second_peak <= 1)) throw std::invalid_argument("clock offset: the second-peak ratio must be within (0, 1]");
  if (!(max_uncertainty_us > 0)) throw std::invalid_argument("clock offset: the largest uncertainty must be positive");
  if (!(min_speed_variation >= 0)) throw std::invalid_argument("clock offset: the least speed variation must not be negative");
}

ClockOffsetEstimator::ClockOffsetEstimator(const ClockOffsetOptions& options) : options_(options) { options_.validate(); }

void ClockOffsetEstimator::add_events(EventSpan events) {
  for (const Event& e : events) {
    if (!started_) {
      started_ = true;
      t0_ = e.t;
    }
    const auto bin = static_cast<std::size_t>((e.t - t0_) / options_.bin_us);
    if (bin >= rate_.size()) {
      // A day of bins at most: beyond, a timestamp has jumped (or the bins are far too fine).
      if (bin >= static_cast<std::size_t>(86400LL * 1000000 / options_.bin_us))
        throw std::runtime_error("clock offset: the events span more than a day (" + std::to_string(t0_) + " to " + std::to_string(e.t) +
                                 " us); align a cut of the recording");
      rate_.resize(bin + 1, 0.0);
    }
    rate_[bin] += 1;
  }
  events_ += events.size();
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A curve on the bins, with the bins it is known on.
struct Curve {
  std::vector<double> value;
  std::vector<char> known;
};

// The log's speed (the norm of each sample's velocities) averaged over each bin [t0 + j·bin,
// t0 + (j+1)·bin) for j in [first, first + count): the piecewise-linear speed integrated
// exactly, so a log sampled faster than the bins is averaged, not aliased. Known where the bin
// lies within the log's span.
Curve binned_speed(const std::vector<VelocitySample>& log, std::int64_t t0, std::int64_t bin, std::int64_t first, std::size_t count) {
  Curve c{std::vector<double>(count, 0.0), std::vector<char>(count, 0)};
  std::vector<double> t(log.size()), s(log.size()), integral(log.size(), 0.0);
  for (std::size_t k = 0; k < log.size(); ++k) {
    t[k] = static_cast<double>(log[k].t);
    double sq = 0;
    for (const double v : log[k].v) sq += v * v;
    s[k] = std::sqrt(sq);
    if (k > 0) integral[k] = integral[k - 1] + 0.5 * (s[k - 1] + s[k]) * (t[k] - t[k - 1]);
  }
  const auto integral_to = [&](double x) {
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), x) - t.begin()) - 1;
    if (k + 1 >= t.size()) return integral.back();
    const double tau = x - t[k], h = t[k + 1] - t[k];
    return integral[k] + s[k] * tau + (s[k + 1] - s[k]) * tau * tau / (2 * h);
  };
  for (std::size_t j = 0; j < count; ++j) {
    const double a = static_cast<double>(t0 + (first + static_cast<std::int64_t>(j)) * bin), b = a + static_cast<double>(bin);
    if (a < t.front() || b > t.back()) continue;
    c.value[j] = (integral_to(b) - integral_to(a)) / (b - a);
    c.known[j] = 1;
  }
  return c;
}

// The curve less its centred moving average over `window` bins (its known bins only).
void high_pass(std::vector<double>& value, const std::vector<char>& known, std::size_t window) {
  if (window < 2) return;
  const std::size_t n = value.size();
  std::vector<double> sum(n + 1, 0.0), count(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    sum[i + 1] = sum[i] + (known[i] ? value[i] : 0.0);
    count[i + 1] = count[i] + (known[i] ? 1.0 : 0.0);
  }
  const std::size_t half = window / 2;
  for (std::size_t i = 0; i < n; ++i) {
    if (!known[i]) continue;
    const std::size_t lo = i > half ? i - half : 0, hi = std::min(n, i + half + 1);
    value[i] -= (sum[hi] - sum[lo]) / (count[hi] - count[lo]);
  }
}

// The sums a correlation needs, over some pairs.
struct PairSums {
  double n = 0, a = 0, b = 0, ab = 0, aa = 0, bb = 0;
  void add(double x, double y) {
    n += 1;
    a += x;
    b += y;
    ab += x * y;
    aa += x * x;
    bb += y * y;
  }
  PairSums& operator+=(const PairSums& o) {
    n += o.n;
    a += o.a;
    b += o.b;
    ab += o.ab;
    aa += o.aa;
    bb += o.bb;
    return *this;
  }
  PairSums operator-(const PairSums& o) const { return {n - o.n, a - o.a, b - o.b, ab - o.ab, aa - o.aa, bb - o.bb}; }
  // Pearson's correlation of the pairs; NaN with fewer than `min_pairs` or no variation.
  double correlation(double min_pairs) const {
    if (n < min_pairs) return kNaN;
    const double cov = ab - a * b / n, va = aa - a * a / n, vb = bb - b * b / n;
    if (va <= 0 || vb <= 0) return kNaN;
    return cov / std::sqrt(va * vb);
  }
};

// The peak of a sampled curve within [lo, hi] and its sub-sample position (a parabola through it
// and its neighbours where both are known); false when none of it is known.
bool refined_peak(const std::vector<double>& c, std::size_t lo, std::size_t hi, std::size_t& at, double& position) {
  bool found = false;
  for (std::size_t i = lo; i <= hi; ++i)
    if (!std::isnan(c[i]) && (!found || c[i] > c[at])) {
      at = i;
      found = true;
    }
  if (!found) return false;
  position = static_cast<double>(at);
  if (at > 0 && at + 1 < c.size() && !std::isnan(c[at - 1]) && !std::isnan(c[at + 1])) {
    const double curvature = c[at - 1] - 2 * c[at] + c[at + 1];
    if (curvature < 0) position += 0.5 * (c[at - 1] - c[at + 1]) / curvature;
  }
  return true;
}

}  // namespace

ClockOffset ClockOffsetEstimator::estimate(const std::vector<VelocitySample>& log) const {
  ClockOffset r;
  r.events = events_;
  const std::int64_t bin = options_.bin_us;
  const auto lags = static_cast<std::size_t>(options_.search_us / bin);  // each way
  // The last bin is cut short by the last event: left out.
  const std::size_t n = rate_.empty() ? 0 : rate_.size() - 1;
  if (n < 10) {
    r.refusal = "too few events to align with (" + std::to_string(events_) + " over " + std::to_string(n) + " bins of " +
                std::to_string(bin) + " us)";
    return r;
  }
  if (log.size() < 2 || log.front().v.empty()) {
    r.refusal = "the motion log has fewer than two samples";
    return r;
  }
  // On the events' bins widened by the window each way: log bin j (index j + lags) pairs with
  // event bin j + lag for an offset of lag bins.
  Curve speed = binned_speed(log, t0_, bin, -static_cast<std::int64_t>(lags), n + 2 * lags);
  // Why no offset could be tried: the two spans, for a log on another clock altogether.
  const auto no_overlap = [&] {
    char what[300];
    std::snprintf(what, sizeof what,
                  "the log (%lld to %lld us) and the events (%lld to %lld us) do not overlap for half the recording at any offset "
                  "within ±%lld ms: another clock altogether, or a wider --search",
                  static_cast<long long>(log.front().t), static_cast<long long>(log.back().t), static_cast<long long>(t0_),
                  static_cast<long long>(t0_ + static_cast<std::int64_t>(rate_.size()) * bin), static_cast<long long>(options_.search_us / 1000));
    return std::string(what);
  };
  if (std::count(speed.known.begin(), speed.known.end(), 1) < static_cast<std::ptrdiff_t>(n / 2)) {
    r.refusal = no_overlap();
    return r;
  }
  {
    PairSums s;
    for (std::size_t j = 0; j < speed.value.size(); ++j)
      if (speed.known[j]) s.add(speed.value[j], 0);
    r.log_speed_variation = s.n > 1 ? std::sqrt(std::max(0.0, (s.aa - s.a * s.a / s.n) / (s.n - 1))) : 0.0;
  }
  if (r.log_speed_variation < options_.min_speed_variation) {
    char what[200];
    std::snprintf(what, sizeof what, "no motion to align with: the log's speed varies by %.3g (standard deviation; at least %.3g needed)",
                  r.log_speed_variation, options_.min_speed_variation);
    r.refusal = what;
    return r;
  }
  Curve rate{std::vector<double>(rate_.begin(), rate_.begin() + static_cast<std::ptrdiff_t>(n)), std::vector<char>(n, 1)};
  const auto window = static_cast<std::size_t>(options_.highpass_us / bin);
  high_pass(rate.value, rate.known, window);
  high_pass(speed.value, speed.known, window);

  // One pass per lag gives every block's sums, so the jackknife's curves come with the full one.
  const auto blocks = static_cast<std::size_t>(options_.blocks);
  const std::size_t curve_size = 2 * lags + 1;
  std::vector<PairSums> sums(curve_size * blocks);
  for (std::size_t l = 0; l < curve_size; ++l) {
    // Offset lag = l - lags: event bin i pairs with log bin i - lag, index i + 2·lags - l.
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t j = i + 2 * lags - l;
      if (speed.known[j]) sums[l * blocks + i * blocks / n].add(rate.value[i], speed.value[j]);
    }
  }
  // A lag whose overlap is under half the recording's bins is not tried: its few pairs could
  // correlate by chance.
  const double min_pairs = std::max(10.0, 0.5 * static_cast<double>(n));
  r.correlation.assign(curve_size, kNaN);
  r.lags_us.resize(curve_size);
  std::vector<PairSums> total(curve_size);
  for (std::size_t l = 0; l < curve_size; ++l) {
    for (std::size_t b = 0; b < blocks; ++b) total[l] += sums[l * blocks + b];
    r.correlation[l] = total[l].correlation(min_pairs);
    r.lags_us[l] = static_cast<double>((static_cast<std::int64_t>(l) - static_cast<std::int64_t>(lags)) * bin);
  }
  std::size_t tried_lo = curve_size, tried_hi = 0;
  for (std::size_t l = 0; l < curve_size; ++l)
    if (!std::isnan(r.correlation[l])) {
      tried_lo = std::min(tried_lo, l);
      tried_hi = l;
    }
  std::size_t at = 0;
  double position = 0;
  if (tried_lo > tried_hi || !refined_peak(r.correlation, tried_lo, tried_hi, at, position)) {
    r.refusal = no_overlap();
    return r;
  }
  r.searched_us = static_cast<double>(std::min(lags - std::min(lags, tried_lo), tried_hi - std::min(tried_hi, lags)) * static_cast<std::size_t>(bin));
  r.offset_us = (position - static_cast<double>(lags)) * static_cast<double>(bin);
  r.peak_correlation = r.correlation[at];
  // The main lobe: the stretch around the peak above half way down to the curve's lowest.
  double lowest = r.peak_correlation;
  for (std::size_t l = tried_lo; l <= tried_hi; ++l)
    if (!std::isnan(r.correlation[l])) lowest = std::min(lowest, r.correlation[l]);
  const double half = 0.5 * (r.peak_correlation + lowest);
  std::size_t lobe_lo = at, lobe_hi = at;
  while (lobe_lo > tried_lo && !std::isnan(r.correlation[lobe_lo - 1]) && r.correlation[lobe_lo - 1] > half) --lobe_lo;
  while (lobe_hi < tried_hi && !std::isnan(r.correlation[lobe_hi + 1]) && r.correlation[lobe_hi + 1] > half) ++lobe_hi;
  for (std::size_t l = tried_lo; l <= tried_hi; ++l)
    if ((l < lobe_lo || l > lobe_hi) && !std::isnan(r.correlation[l])) r.second_peak = std::max(r.second_peak, r.correlation[l]);

  // The jackknife: each block left out in turn, the peak found again within the main lobe.
  std::vector<double> without(curve_size, kNaN);
  double mean = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    for (std::size_t l = lobe_lo; l <= lobe_hi; ++l) without[l] = (total[l] - sums[l * blocks + b]).correlation(10.0);
    std::size_t block_at = 0;
    double block_position = 0;
    if (!refined_peak(without, lobe_lo, lobe_hi, block_at, block_position)) block_position = position;
    r.block_offsets_us.push_back((block_position - static_cast<double>(lags)) * static_cast<double>(bin));
    mean += r.block_offsets_us.back() / static_cast<double>(blocks);
  }
  double spread = 0;
  for (const double o : r.block_offsets_us) spread += (o - mean) * (o - mean);
  r.uncertainty_us = std::sqrt(spread * static_cast<double>(blocks - 1) / static_cast<double>(blocks));
  char what[300];
  if (at == tried_lo || at == tried_hi) {
    std::snprintf(what, sizeof what, "the correlation peaks at the search window's edge (%.1f ms): the offset may lie beyond; widen --search",
                  r.lags_us[at] / 1000);
    r.refusal = what;
  } else if (r.peak_correlation < options_.min_correlation) {
    std::snprintf(what, sizeof what,
                  "the peak is too weak to mean an offset: correlation %.3f at %.1f ms (at least %.2f needed); the motion may not "
                  "vary enough, or the events may not follow it",
                  r.peak_correlation, r.offset_us / 1000, options_.min_correlation);
    r.refusal = what;
  } else if (r.second_peak >= options_.max_second_peak * r.peak_correlation) {
    std::snprintf(what, sizeof what,
                  "ambiguous: a second peak (correlation %.3f) nearly as high as the best (%.3f at %.1f ms); a periodic or too "
                  "short motion, or a narrower --search may help",
                  r.second_peak, r.peak_correlation, r.offset_us / 1000);
    r.refusal = what;
  } else if (r.uncertainty_us > options_.max_uncertainty_us) {
    std::snprintf(what, sizeof what,
                  "unstable: %.1f ms, but leaving out each of %d stretches of the recording in turn gives ±%.1f ms (the "
                  "jackknife; at most %.1f accepted); a recording-long trend may need --highpass (e.g. 100ms), or a longer recording",
                  r.offset_us / 1000, options_.blocks, r.uncertainty_us / 1000, options_.max_uncertainty_us / 1000);
    r.refusal = what;
  }
  return r;
}

}  // namespace imd
