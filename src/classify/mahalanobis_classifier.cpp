#include "classify/mahalanobis_classifier.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "events/time_arithmetic.hpp"

namespace imd {

double mahalanobis_distance(double vx, double vy, const FlowPrediction& p) {
  // S⁻¹ of a 2 x 2 symmetric matrix, written out; S is positive definite by construction.
  const double dx = vx - p.mu_vx, dy = vy - p.mu_vy;
  const double det = p.s_vx * p.s_vy - p.s_vxvy * p.s_vxvy;
  const double q = (p.s_vy * dx * dx - 2 * p.s_vxvy * dx * dy + p.s_vx * dy * dy) / det;
  return std::sqrt(std::max(q, 0.0));
}

void ClassifierOptions::validate() const {
  if (!(threshold >= 0) || !std::isfinite(threshold)) throw std::invalid_argument("classification: the threshold T must be a number >= 0");
  if (!(step_s > 0) || !(step_s <= 1)) throw std::invalid_argument("classification: the prediction step must be within (0, 1] s");
}

MahalanobisClassifier::MahalanobisClassifier(const FlowPredictor& model, const ClassifierOptions& options)
    : model_(model), options_(options), step_us_(std::llround(options.step_s * 1e6)) {
  options.validate();
}

void MahalanobisClassifier::push_velocity(const VelocitySample& v) {
  if (history_.empty()) grid_origin_ = v.t;
  history_.push(v);
  if (options_.time_aligned) cached_step_ = INT64_MIN;  // the span averages around now changed
  else latest_ = model_.field(v.v);
}

const FlowField& MahalanobisClassifier::field_for(const FlowEvent& f) {
  if (!options_.time_aligned) return latest_;
  const std::int64_t t = f.event.t - grid_origin_;
  const std::int64_t end = floor_div(t, step_us_);
  const std::int64_t begin = floor_div(t - std::llround(static_cast<double>(f.span_s) * 1e6), step_us_);
  if (end != cached_step_) {
    cache_.clear();
    cached_step_ = end;
  }
  auto it = cache_.find(end - begin);
  if (it == cache_.end()) it = cache_.emplace(end - begin, model_.field(history_.average(grid_origin_ + begin * step_us_, grid_origin_ + end * step_us_))).first;
  return it->second;
}

std::optional<FlowPrediction> MahalanobisClassifier::prediction(const FlowEvent& f) {
  if (history_.empty()) return std::nullopt;
  FlowPrediction p = field_for(f).at(f.event.x, f.event.y);
  if (options_.fit_covariance) {
    p.s_vx += f.var_vx;
    p.s_vxvy += f.cov_vxvy;
    p.s_vy += f.var_vy;
  }
  return p;
}

void MahalanobisClassifier::process(std::span<const FlowEvent> flow, std::vector<LabelledEvent>& out) {
  for (const FlowEvent& f : flow) {
    const std::optional<FlowPrediction> p = prediction(f);
    const double d = p ? mahalanobis_distance(f.vx, f.vy, *p) : std::numeric_limits<double>::infinity();
    out.push_back({f, static_cast<float>(d), p && d > options_.threshold ? 1u : 0u});
  }
}

}  // namespace imd
