#include "tracking/line_fit.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace imd {

void LineFit::add(double x, double y, std::int64_t t_us) {
  if (!has_origin_) {
    x0_ = x, y0_ = y, t0_ = t_us;
    has_origin_ = true;
  }
  const double a = x - x0_, b = y - y0_, c = static_cast<double>(t_us - t0_) * 1e-6 * scale_;
  ++n_;
  sx_ += a, sy_ += b, st_ += c;
  sxx_ += a * a, syy_ += b * b, stt_ += c * c, sxy_ += a * b, sxt_ += a * c, syt_ += b * c;
}

void LineFit::remove(double x, double y, std::int64_t t_us) {
  const double a = x - x0_, b = y - y0_, c = static_cast<double>(t_us - t0_) * 1e-6 * scale_;
  --n_;
  sx_ -= a, sy_ -= b, st_ -= c;
  sxx_ -= a * a, syy_ -= b * b, stt_ -= c * c, sxy_ -= a * b, sxt_ -= a * c, syt_ -= b * c;
}

void LineFit::clear() { *this = LineFit(scale_); }

namespace {

// The eigenvector of the largest eigenvalue of a covariance c, unit length. The time scale makes
// time's variance dominate, so power iteration from the least-squares slopes (x and y regressed
// on t) converges at once: each step shrinks the error by λ2/λ1, and by Cauchy interlacing λ2 is
// at most the trace left outside the start's Rayleigh quotient r, λ1 at least r. Four steps at a
// ratio below 1e-4 leave an error under 1e-16 of the start's, below double rounding; a weaker
// separation (a cluster spanning little time against its spread in space) takes the direct
// eigen solver, which costs about ten times as much.
Eigen::Vector3d principal_direction(const Eigen::Matrix3d& c) {
  Eigen::Vector3d v(c(0, 2) / c(2, 2), c(1, 2) / c(2, 2), 1.0);
  v.normalize();
  const double r = v.dot(c * v);
  if (std::isfinite(r) && c.trace() - r <= 1e-4 * r) {
    for (int step = 0; step < 4; ++step) v = (c * v).normalized();
    return v;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(c);
  return solver.eigenvectors().col(2);  // the largest eigenvalue's
}

}  // namespace

std::optional<ImageVelocity> LineFit::velocity() const {
  if (n_ < 2) return std::nullopt;
  const double n = n_, mx = sx_ / n, my = sy_ / n, mt = st_ / n;
  Eigen::Matrix3d c;
  c(0, 0) = sxx_ / n - mx * mx;
  c(1, 1) = syy_ / n - my * my;
  c(2, 2) = stt_ / n - mt * mt;
  c(0, 1) = c(1, 0) = sxy_ / n - mx * my;
  c(0, 2) = c(2, 0) = sxt_ / n - mx * mt;
  c(1, 2) = c(2, 1) = syt_ / n - my * mt;
  // Variances below these are rounding left over from the running sums: one pixel, one time.
  const double spatial = c(0, 0) + c(1, 1), temporal = c(2, 2);
  if (!(temporal > 1e-9) || !(spatial > 1e-9)) return std::nullopt;
  const Eigen::Vector3d d = principal_direction(c);
  if (!(std::abs(d.z()) > 1e-9)) return std::nullopt;  // a line within one instant
  const double vx = d.x() / d.z() * scale_, vy = d.y() / d.z() * scale_;
  if (!std::isfinite(vx) || !std::isfinite(vy)) return std::nullopt;
  return ImageVelocity{static_cast<float>(vx), static_cast<float>(vy)};
}

std::optional<LineFit::TimeMoments> LineFit::time_moments() const {
  const double n = n_, mx = sx_ / n, my = sy_ / n, mt = st_ / n;
  const double ctt = stt_ / n - mt * mt;
  if (!(ctt > 1e-12)) return std::nullopt;
  return TimeMoments{mx, my, ctt, sxt_ / n - mx * mt, syt_ / n - my * mt};
}

std::optional<ImageVelocity> LineFit::slopes() const {
  if (n_ < 2) return std::nullopt;
  const std::optional<TimeMoments> m = time_moments();
  if (!m) return std::nullopt;
  // Time is in scaled units (px): slopes per second are scale_ times slopes per unit.
  return ImageVelocity{static_cast<float>(m->cxt / m->ctt * scale_), static_cast<float>(m->cyt / m->ctt * scale_)};
}

std::optional<LineFit::VelocityCovariance> LineFit::velocity_covariance() const {
  if (n_ < 3) return std::nullopt;
  const std::optional<TimeMoments> m = time_moments();
  if (!m) return std::nullopt;
  const double n = n_, mx = m->mx, my = m->my, ctt = m->ctt, cxt = m->cxt, cyt = m->cyt;
  constexpr double quantisation = 1.0 / 12;
  const double rxx = std::max(sxx_ / n - mx * mx - cxt * cxt / ctt, quantisation);
  const double ryy = std::max(syy_ / n - my * my - cyt * cyt / ctt, quantisation);
  double rxy = sxy_ / n - mx * my - cxt * cyt / ctt;
  rxy = std::clamp(rxy, -std::sqrt(rxx * ryy), std::sqrt(rxx * ryy));
  // Time is in scaled units (px): slopes per second are scale_ times slopes per unit.
  const double denominator = (n - 2) * ctt / (scale_ * scale_);
  return VelocityCovariance{rxx / denominator, rxy / denominator, ryy / denominator};
}

LineFit::Centroid LineFit::centroid() const {
  if (n_ == 0) return {};
  const double n = n_;
  return {x0_ + sx_ / n, y0_ + sy_ / n, t0_, st_ / n / scale_ * 1e6};
}

}  // namespace imd
