// The line fit: exact on exact lines, and no velocity (never NaN) for degenerate clusters.

#include "tracking/line_fit.hpp"

#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(LineFit, RecoversTheVelocityOfPointsOnALine) {
  for (const double scale : {1e3, 1e4, 1e5}) {
    LineFit fit(scale);
    for (int i = 0; i < 40; ++i) {
      const double t = i * 0.01;  // 10 ms apart
      fit.add(100 + 80 * t, 50 - 30 * t, static_cast<std::int64_t>(i * 10000));
    }
    const auto v = fit.velocity();
    ASSERT_TRUE(v);
    EXPECT_NEAR(v->vx, 80, 1e-3) << scale;
    EXPECT_NEAR(v->vy, -30, 1e-3) << scale;
  }
}

TEST(LineFit, RemovingPointsLeavesTheFitOfTheRest) {
  LineFit fit(1e4);
  fit.add(0, 0, 0);      // an outlier, then removed
  fit.add(90, 90, 1000);
  for (int i = 0; i < 20; ++i) fit.add(10 + i, 20, 10000 + i * 10000);  // 100 px/s along x
  fit.remove(0, 0, 0);
  fit.remove(90, 90, 1000);
  EXPECT_EQ(fit.count(), 20);
  const auto v = fit.velocity();
  ASSERT_TRUE(v);
  EXPECT_NEAR(v->vx, 100, 1e-3);
  EXPECT_NEAR(v->vy, 0, 1e-3);
}

TEST(LineFit, DegenerateClustersHaveNoVelocity) {
  LineFit one(1e4);
  one.add(5, 5, 100);
  EXPECT_FALSE(one.velocity());  // one event
  LineFit instant(1e4);
  for (int i = 0; i < 10; ++i) instant.add(i, 2 * i, 100);
  EXPECT_FALSE(instant.velocity());  // no time span: a line within one instant
  EXPECT_FALSE(one.slopes());
  EXPECT_FALSE(instant.slopes());
  LineFit pixel(1e4);
  for (int i = 0; i < 10; ++i) pixel.add(7, 9, i * 1000);
  EXPECT_FALSE(pixel.velocity());  // one pixel: a line along t alone
  LineFit empty(1e4);
  EXPECT_FALSE(empty.velocity());
}

}  // namespace
}  // namespace imd

namespace imd {
namespace {

TEST(LineFit, SlopesAndVelocityCovarianceAreOrdinaryLeastSquares) {
  // Points off a line by known residuals: the slopes of ordinary least squares and their
  // covariance, σ²/Σ(t − t̄)² with σ² the residual (co)variance over n − 2, computed directly here.
  LineFit fit(1e4);
  const int n = 30;
  std::vector<double> t(n), x(n), y(n);
  for (int i = 0; i < n; ++i) {
    t[i] = i * 0.005;
    x[i] = 40 + 100 * t[i] + ((i * 7) % 5 - 2) * 0.8;
    y[i] = 80 - 50 * t[i] + ((i * 3) % 4 - 1.5) * 0.6;
    fit.add(x[i], y[i], static_cast<std::int64_t>(std::llround(t[i] * 1e6)));
  }
  double mt = 0, mx = 0, my = 0;
  for (int i = 0; i < n; ++i) mt += t[i] / n, mx += x[i] / n, my += y[i] / n;
  double stt = 0, sxt = 0, syt = 0;
  for (int i = 0; i < n; ++i) stt += (t[i] - mt) * (t[i] - mt), sxt += (x[i] - mx) * (t[i] - mt), syt += (y[i] - my) * (t[i] - mt);
  const double bx = sxt / stt, by = syt / stt;
  double rxx = 0, rxy = 0, ryy = 0;
  for (int i = 0; i < n; ++i) {
    const double ex = x[i] - mx - bx * (t[i] - mt), ey = y[i] - my - by * (t[i] - mt);
    rxx += ex * ex, rxy += ex * ey, ryy += ey * ey;
  }
  const auto slopes = fit.slopes();
  ASSERT_TRUE(slopes);
  EXPECT_NEAR(slopes->vx, bx, 1e-5 * std::abs(bx));
  EXPECT_NEAR(slopes->vy, by, 1e-5 * std::abs(by));
  const auto c = fit.velocity_covariance();
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->var_vx, rxx / (n - 2) / stt, 1e-6 * c->var_vx);
  EXPECT_NEAR(c->var_vy, ryy / (n - 2) / stt, 1e-6 * c->var_vy);
  EXPECT_NEAR(c->cov_vxvy, rxy / (n - 2) / stt, 1e-6 * std::sqrt(c->var_vx * c->var_vy));
  const auto centroid = fit.centroid();
  EXPECT_NEAR(centroid.x, mx, 1e-9);
  EXPECT_NEAR(centroid.y, my, 1e-9);
  EXPECT_NEAR(static_cast<double>(centroid.origin_us) + centroid.offset_us, mt * 1e6, 1e-3);
}

// The velocity of the principal axis of points (x, y, scale·t), from Eigen's iterative solver
// on their covariance computed here: the total least-squares line the fit stands for.
Eigen::Vector2d principal_axis_velocity(const std::vector<std::array<double, 3>>& points, double scale) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += Eigen::Vector3d(p[0], p[1], scale * p[2]) / static_cast<double>(points.size());
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const auto& p : points) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], scale * p[2]) - mean;
    c += d * d.transpose();
  }
  const Eigen::Vector3d axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvectors().col(2);
  return {axis.x() / axis.z() * scale, axis.y() / axis.z() * scale};
}

TEST(LineFit, VelocityIsThePrincipalAxisForLongAndForShortSpans) {
  // Jittered points of a moving corner: over 0.2 s (time's variance dominates by far) and over
  // 2 ms with 3 px of jitter (space's is no longer small against it: a line nearly within one
  // instant), the fit's velocity against the principal axis of the same points.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-1.5, 1.5);
  for (const double span_s : {0.2, 0.002}) {
    for (int trial = 0; trial < 20; ++trial) {
      LineFit fit(1e4);
      std::vector<std::array<double, 3>> points;
      for (int i = 0; i < 25; ++i) {
        const double t = span_s * i / 24;
        const auto t_us = static_cast<std::int64_t>(std::llround(t * 1e6));
        const double x = std::round(50 + 120 * t + jitter(rng)), y = std::round(60 - 40 * t + jitter(rng));
        fit.add(x, y, t_us);
        points.push_back({x, y, static_cast<double>(t_us) * 1e-6});
      }
      const auto v = fit.velocity();
      ASSERT_TRUE(v) << span_s;
      const Eigen::Vector2d expected = principal_axis_velocity(points, 1e4);
      EXPECT_NEAR(v->vx, expected.x(), 3e-7 * std::max(1.0, std::abs(expected.x()))) << span_s << " s, trial " << trial;
      EXPECT_NEAR(v->vy, expected.y(), 3e-7 * std::max(1.0, std::abs(expected.y()))) << span_s << " s, trial " << trial;
    }
  }
}

TEST(LineFit, VelocityCovarianceOfExactPointsIsThePixelQuantisationFloor) {
  LineFit fit(1e4);
  for (int i = 0; i < 10; ++i) fit.add(i, 2 * i, i * 10000);  // 100, 200 px/s, exactly
  const auto c = fit.velocity_covariance();
  ASSERT_TRUE(c);
  double stt = 0;
  for (int i = 0; i < 10; ++i) stt += (i * 0.01 - 0.045) * (i * 0.01 - 0.045);
  EXPECT_NEAR(c->var_vx, (10.0 / 12) / 8 / stt, 1e-6 * c->var_vx);  // n·(1/12) over (n − 2)·Σ(t − t̄)²
  EXPECT_NEAR(c->cov_vxvy, 0, 1e-9);
  LineFit two(1e4);
  two.add(0, 0, 0);
  two.add(1, 1, 1000);
  EXPECT_FALSE(two.velocity_covariance());
}

}  // namespace
}  // namespace imd
