#pragma once
// The velocity of a cluster: the principal direction of its events in (x, y, s·t), from running
// sums that events enter and leave in O(1).

#include <array>
#include <cstdint>
#include <optional>

#include "events/ground_truth.hpp"

namespace imd {

class LineFit {
 public:
  explicit LineFit(double time_scale_px_per_s) : scale_(time_scale_px_per_s) {}
  // Coordinates are taken relative to an origin (set by the first add after clear or rebase),
  // so that the sums stay small and exact enough.
  void add(double x, double y, std::int64_t t_us);
  void remove(double x, double y, std::int64_t t_us);
  void clear();
  int count() const { return n_; }
  // dx/dt, dy/dt in px/s; none for degenerate clusters: fewer than two events, no time span,
  // one pixel only, or all at one time.
  std::optional<ImageVelocity> velocity() const;
  // The least-squares slopes of x(t) and y(t), px/s: the velocity() of a cluster spanning more
  // time than space, at a fraction of its cost. None for fewer than two events or no time span.
  std::optional<ImageVelocity> slopes() const;
  // The covariance of the velocity as least-squares slopes of x(t) and y(t): the residual
  // (co)variance over (n − 2)·n·var(t), positions jittering at least by a pixel's quantisation
  // (1/12 px²). None for fewer than three events or no time span.
  struct VelocityCovariance {
    double var_vx = 0, cov_vxvy = 0, var_vy = 0;
  };
  std::optional<VelocityCovariance> velocity_covariance() const;
  // The events' centroid: where the fitted line passes at the mean time, origin_us +
  // offset_us. The time stays split so that a clock far from zero (2^62 µs) loses nothing: a
  // double there resolves only 1024 µs.
  struct Centroid {
    double x = 0, y = 0;
    std::int64_t origin_us = 0;
    double offset_us = 0;
    // Seconds from the mean time to t.
    double seconds_to(std::int64_t t_us) const { return (static_cast<double>(t_us - origin_us) - offset_us) * 1e-6; }
    // Where a line through here with velocity v is at time t.
    std::array<double, 2> moved(ImageVelocity v, std::int64_t t_us) const {
      const double dt = seconds_to(t_us);
      return {x + v.vx * dt, y + v.vy * dt};
    }
  };
  Centroid centroid() const;

 private:
  // The means of x and y and the (co)variances of time with itself, x and y (time scaled), which
  // the slopes and their covariance share; none without a time span. n_ >= 1.
  struct TimeMoments {
    double mx, my, ctt, cxt, cyt;
  };
  std::optional<TimeMoments> time_moments() const;

  double scale_;
  bool has_origin_ = false;
  double x0_ = 0, y0_ = 0;
  std::int64_t t0_ = 0;
  int n_ = 0;
  double sx_ = 0, sy_ = 0, st_ = 0, sxx_ = 0, syy_ = 0, stt_ = 0, sxy_ = 0, sxt_ = 0, syt_ = 0;
};

}  // namespace imd
