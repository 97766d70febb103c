#include "egomotion/flow_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

std::optional<FlowStatistics> scene_statistics(std::span<const CornerTracker::Cluster> active, int min_clusters) {
  int n = 0;
  double sx = 0, sy = 0;
  for (const auto& c : active)
    if (c.velocity) {
      ++n;
      sx += c.velocity->vx;
      sy += c.velocity->vy;
    }
  if (n < min_clusters || 2 * static_cast<std::size_t>(n) < active.size()) return std::nullopt;
  FlowStatistics s;
  s.clusters = n;
  s.mu_vx = sx / n;
  s.mu_vy = sy / n;
  for (const auto& c : active)
    if (c.velocity) {
      const double dx = c.velocity->vx - s.mu_vx, dy = c.velocity->vy - s.mu_vy;
      s.s_vx += dx * dx;
      s.s_vxvy += dx * dy;
      s.s_vy += dy * dy;
    }
  s.s_vx /= n;
  s.s_vxvy /= n;
  s.s_vy /= n;
  return s;
}

std::array<double, 3> covariance_to_cholesky(double s_vx, double s_vxvy, double s_vy, double floor) {
  const double a = std::sqrt(std::max(s_vx, floor));
  const double b = s_vxvy / a;
  const double c = std::sqrt(std::max(s_vy - b * b, floor));
  return {std::log(a), b, std::log(c)};
}

std::array<double, 3> cholesky_to_covariance(const std::array<double, 3>& l) {
  const double a = std::exp(l[0]), b = l[1], c = std::exp(l[2]);
  return {a * a, a * b, b * b + c * c};
}

}  // namespace imd
