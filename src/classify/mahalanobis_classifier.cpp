#include "classify/mahalanobis_classifier.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace imd {

double mahalanobis_distance(double vx, double vy, const FlowPrediction& p) {
  // S⁻¹ of a 2 x 2 symmetric matrix, written out; S is positive definite by construction.
  const double dx = vx - p.mu_vx, dy = vy - p.mu_vy;
  const double det = p.s_vx * p.s_vy - p.s_vxvy * p.s_vxvy;
  const double q = (p.s_vy * dx * dx - 2 * p.s_vxvy * dx * dy + p.s_vx * dy * dy) / det;
  return std::sqrt(std::max(q, 0.0));
}

MahalanobisClassifier::MahalanobisClassifier(const EgoMotionModel& model, double threshold) : model_(model), threshold_(threshold) {
  if (!(threshold >= 0) || !std::isfinite(threshold)) throw std::invalid_argument("classification: the threshold T must be a number >= 0");
}

void MahalanobisClassifier::set_velocity(const std::vector<double>& velocity) {
  prediction_ = model_.predict(velocity);
  has_prediction_ = true;
}

void MahalanobisClassifier::process(std::span<const FlowEvent> flow, std::vector<LabelledEvent>& out) const {
  for (const FlowEvent& f : flow) {
    const double d = has_prediction_ ? mahalanobis_distance(f.vx, f.vy, prediction_) : std::numeric_limits<double>::infinity();
    out.push_back({f, static_cast<float>(d), has_prediction_ && d > threshold_ ? 1u : 0u});
  }
}

}  // namespace imd
