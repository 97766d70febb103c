#pragma once
// The scene's flow statistics at one moment (paper, Algorithm 2): the mean and covariance of
// the velocities of the informative active clusters, when there are enough of them.

#include <array>
#include <optional>
#include <span>

#include "tracking/corner_tracker.hpp"

namespace imd {

struct FlowStatistics {
  double mu_vx = 0, mu_vy = 0;           // px/s
  double s_vx = 0, s_vxvy = 0, s_vy = 0;  // (px/s)²
  int clusters = 0;                      // informative clusters they come from
};

// None unless at least `min_clusters` active clusters are informative (with a velocity) and
// they are at least half of the active clusters.
std::optional<FlowStatistics> scene_statistics(std::span<const CornerTracker::Cluster> active, int min_clusters);

// The covariance as three unconstrained numbers and back: (log √s_vx, s_vxvy/√s_vx, log √schur)
// of its Cholesky factor, so that any three predicted numbers give a symmetric positive
// definite matrix. Variances are floored at `floor` first (a scene of identical velocities has
// none, and the Mahalanobis distance needs an inverse).
std::array<double, 3> covariance_to_cholesky(double s_vx, double s_vxvy, double s_vy, double floor);
std::array<double, 3> cholesky_to_covariance(const std::array<double, 3>& l);

}  // namespace imd
