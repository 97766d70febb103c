#include "objects/normal_flow.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace imd {

namespace {

struct Sample {
  float dx, dy, dt;  // px, px, s (dt <= 0: before the event)
};

// Least squares of dt = a + gx·dx + gy·dy over the samples not marked out; false if degenerate.
bool fit_plane(const std::array<Sample, 25>& s, int n, const std::array<bool, 25>& out, double& a, double& gx, double& gy) {
  double s1 = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, st = 0, sxt = 0, syt = 0;
  for (int i = 0; i < n; ++i) {
    if (out[static_cast<std::size_t>(i)]) continue;
    const Sample& p = s[static_cast<std::size_t>(i)];
    s1 += 1;
    sx += p.dx;
    sy += p.dy;
    sxx += p.dx * p.dx;
    syy += p.dy * p.dy;
    sxy += p.dx * p.dy;
    st += p.dt;
    sxt += p.dx * p.dt;
    syt += p.dy * p.dt;
  }
  // Cramer's rule on the 3×3 normal equations.
  const double m00 = s1, m01 = sx, m02 = sy, m11 = sxx, m12 = sxy, m22 = syy;
  const double c00 = m11 * m22 - m12 * m12, c01 = m02 * m12 - m01 * m22, c02 = m01 * m12 - m02 * m11;
  const double det = m00 * c00 + m01 * c01 + m02 * c02;
  if (!(std::abs(det) > 1e-6 * s1 * s1 * s1)) return false;
  const double c11 = m00 * m22 - m02 * m02, c12 = m01 * m02 - m00 * m12, c22 = m00 * m11 - m01 * m01;
  a = (c00 * st + c01 * sxt + c02 * syt) / det;
  gx = (c01 * st + c11 * sxt + c12 * syt) / det;
  gy = (c02 * st + c12 * sxt + c22 * syt) / det;
  return true;
}

}  // namespace

namespace {

constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::min();
// Times are rebased once they pass this many µs after the base (about 18 minutes).
constexpr std::int64_t kRebaseAfterUs = std::int64_t{1} << 30;

}  // namespace

NormalFlowEstimator::NormalFlowEstimator(SensorGeometry geometry, const NormalFlowParameters& parameters)
    : width_(geometry.width), height_(geometry.height), parameters_(parameters),
      span_us_(static_cast<std::int64_t>(std::llround(parameters.span_s * 1e6))),
      burst_gap_us_(static_cast<std::int64_t>(std::llround(parameters.burst_gap_s * 1e6))),
      correlation_us_(static_cast<std::int64_t>(std::llround(parameters.correlation_s * 1e6))) {
  if (!geometry.valid()) throw std::invalid_argument("normal flow: invalid sensor size");
  if (!(parameters.span_s > 0) || parameters.span_s > 100 || parameters.min_points < 3 || parameters.min_points > 25 ||
      !(parameters.outlier_factor > 0) || !(parameters.burst_gap_s >= 0) || parameters.burst_gap_s > 100 ||
      parameters.min_neighbours < 0 || parameters.min_neighbours > 8 || !(parameters.correlation_s >= 0) || parameters.correlation_s > 100)
    throw std::invalid_argument("normal flow: span must be in (0, 100] s, min points 3 to 25, outlier factor > 0, burst gap in [0, 100] s, neighbours 0 to 8, correlation time in [0, 100] s");
  for (auto& s : surface_) s.assign(static_cast<std::size_t>(width_) * height_, kNone);
  for (auto& s : last_) s.assign(static_cast<std::size_t>(width_) * height_, kNone);
}

void NormalFlowEstimator::rebase(std::int64_t t) {
  const std::int64_t shift = t - base_ - kRebaseAfterUs / 2;
  for (auto* arrays : {&surface_, &last_})
    for (std::vector<std::int32_t>& a : *arrays)
      for (std::int32_t& v : a) v = v == kNone || v - shift < -kRebaseAfterUs / 4 ? kNone : static_cast<std::int32_t>(v - shift);
  base_ += shift;
}

bool NormalFlowEstimator::update(const Event& e, NormalFlow& flow, bool fit) {
  if (!started_) {
    started_ = true;
    base_ = e.t;
  }
  // Events come in time order, so e.t >= base_; the difference in unsigned arithmetic cannot overflow.
  if (static_cast<std::uint64_t>(e.t) - static_cast<std::uint64_t>(base_) >= static_cast<std::uint64_t>(kRebaseAfterUs)) {
    if (static_cast<std::uint64_t>(e.t) - static_cast<std::uint64_t>(base_) >= static_cast<std::uint64_t>(2 * kRebaseAfterUs)) {
      // A jump far beyond every span: nothing before it is recent.
      for (auto* arrays : {&surface_, &last_})
        for (std::vector<std::int32_t>& a : *arrays) std::fill(a.begin(), a.end(), kNone);
      base_ = e.t;
    } else {
      rebase(e.t);
    }
  }
  const std::int64_t now = e.t - base_;
  std::vector<std::int32_t>& surface = surface_[e.p ? 1 : 0];
  const std::size_t pixel = static_cast<std::size_t>(e.y) * width_ + e.x;
  std::int32_t& last = last_[e.p ? 1 : 0][pixel];
  // kNone is older than any burst gap, so it starts a burst.
  const bool starts_burst = now - last > burst_gap_us_;
  last = static_cast<std::int32_t>(now);
  if (!starts_burst) return false;
  // Background activity fires alone: an event none of whose 8 neighbours fired lately stays out
  // of the surface, so that it neither gives a flow nor spoils its neighbours' fits.
  {
    const std::vector<std::int32_t>& latest = last_[e.p ? 1 : 0];
    int near = 0;
    for (int y = std::max(0, e.y - 1); y <= std::min<int>(static_cast<int>(height_) - 1, e.y + 1); ++y)
      for (int x = std::max(0, e.x - 1); x <= std::min<int>(static_cast<int>(width_) - 1, e.x + 1); ++x)
        near += (x != e.x || y != e.y) && now - latest[static_cast<std::size_t>(y) * width_ + static_cast<std::size_t>(x)] <= correlation_us_;
    if (near < parameters_.min_neighbours) return false;
  }
  surface[pixel] = static_cast<std::int32_t>(now);
  if (!fit) return false;
  std::array<Sample, 25> samples;
  int n = 0, centre = 0;
  const int x0 = e.x, y0 = e.y;
  const int xa = std::max(0, x0 - 2), xb = std::min<int>(static_cast<int>(width_) - 1, x0 + 2);
  const int ya = std::max(0, y0 - 2), yb = std::min<int>(static_cast<int>(height_) - 1, y0 + 2);
  // Without branches (recent or not is a coin toss at an edge): every sample is written, and
  // kept by advancing n.
  for (int y = ya; y <= yb; ++y) {
    const std::int32_t* row = surface.data() + static_cast<std::size_t>(y) * width_;
    for (int x = xa; x <= xb; ++x) {
      const std::int64_t age = now - row[x];  // kNone's age exceeds any span
      const bool recent = age <= span_us_;
      samples[static_cast<std::size_t>(n)] = {static_cast<float>(x - x0), static_cast<float>(y - y0), -1e-6f * static_cast<float>(age)};
      centre = x == x0 && y == y0 ? n : centre;
      n += recent;
    }
  }
  if (n < parameters_.min_points) return false;
  std::array<bool, 25> out{};
  double a = 0, gx = 0, gy = 0;
  if (!fit_plane(samples, n, out, a, gx, gy)) return false;
  double sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const Sample& p = samples[static_cast<std::size_t>(i)];
    const double r = p.dt - (a + gx * p.dx + gy * p.dy);
    sum2 += r * r;
  }
  const double limit = std::max(parameters_.outlier_factor * std::sqrt(sum2 / n), 1e-3);
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    const Sample& p = samples[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = std::abs(p.dt - (a + gx * p.dx + gy * p.dy)) > limit;
    kept += !out[static_cast<std::size_t>(i)];
  }
  // The event must lie on its own plane: an event of background activity among an edge's
  // timestamps is the outlier of its fit.
  if (out[static_cast<std::size_t>(centre)]) return false;
  if (kept < n) {
    if (kept < parameters_.min_points || !fit_plane(samples, n, out, a, gx, gy)) return false;
  }
  const double g = std::sqrt(gx * gx + gy * gy);
  if (!(g > 1e-7)) return false;  // faster than 10^7 px/s: a plane with no slope
  flow.nx = static_cast<float>(gx / g);
  flow.ny = static_cast<float>(gy / g);
  flow.speed = static_cast<float>(1 / g);
  return true;
}

}  // namespace imd
