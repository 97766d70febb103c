#pragma once
// What an ego-motion model predicts for one robot velocity: the flow's mean as a quadratic
// polynomial in the image position (a rotating camera's flow is exactly that; a global model
// has only the constant term) and its covariance, a constant plus a part that grows with the
// square of the predicted speed. Evaluating it at a pixel is a few multiply-adds, so it can be
// done per event.

#include <array>

namespace imd {

struct FlowPrediction {
  double mu_vx = 0, mu_vy = 0;
  double s_vx = 0, s_vxvy = 0, s_vy = 0;  // symmetric positive definite
};

struct FlowField {
  // Position normalisation: u = (x − cx) / half_width, w = (y − cy) / half_height.
  double cx = 0, cy = 0, half_width = 1, half_height = 1;
  // Coefficients of [1, u, w, u², u·w, w²].
  std::array<double, 6> mean_x{}, mean_y{};
  // Covariance = constant + speed² · per_speed2 (each as s_vx, s_vxvy, s_vy).
  std::array<double, 3> constant{}, per_speed2{};

  static std::array<double, 6> basis(double u, double w) { return {1, u, w, u * u, u * w, w * w}; }
  // A zero field whose positions are normalised to [−1, 1] over a sensor of this size.
  static FlowField normalised_for(double width, double height) {
    FlowField f;
    f.cx = f.half_width = width / 2;
    f.cy = f.half_height = height / 2;
    return f;
  }
  // A field with the same prediction everywhere.
  static FlowField uniform(const FlowPrediction& p) {
    FlowField f;
    f.mean_x[0] = p.mu_vx;
    f.mean_y[0] = p.mu_vy;
    f.constant = {p.s_vx, p.s_vxvy, p.s_vy};
    return f;
  }
  // The normalised position (u, w) of pixel (x, y).
  std::array<double, 2> normalise(double x, double y) const { return {(x - cx) / half_width, (y - cy) / half_height}; }
  FlowPrediction at(double x, double y) const {
    const auto [u, w] = normalise(x, y);
    const auto b = basis(u, w);
    FlowPrediction p;
    for (int i = 0; i < 6; ++i) {
      p.mu_vx += mean_x[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
      p.mu_vy += mean_y[static_cast<std::size_t>(i)] * b[static_cast<std::size_t>(i)];
    }
    const double speed2 = p.mu_vx * p.mu_vx + p.mu_vy * p.mu_vy;
    p.s_vx = constant[0] + speed2 * per_speed2[0];
    p.s_vxvy = constant[1] + speed2 * per_speed2[1];
    p.s_vy = constant[2] + speed2 * per_speed2[2];
    return p;
  }
};

}  // namespace imd
