#pragma once
// Independent-motion classification (paper, Section III-D): each flow event's velocity against
// the flow the ego-motion model predicts for the robot's velocity; the Mahalanobis distance
// d = sqrt((v − mu)ᵀ S⁻¹ (v − mu)) above T labels it independent motion.
//
// The paper predicts from the latest velocity sample. imd's defaults align the prediction in
// time with the measurement: a flow event's velocity is a line fitted over a span of time, so
// it is compared with the prediction for the robot's velocity averaged over that span; and the
// fit's own covariance is added to the predicted one, so a badly fitted cluster does not look
// independent. Position-aware models are evaluated at the event's pixel.

#include <cstdint>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "egomotion/flow_predictor.hpp"
#include "egomotion/velocity_history.hpp"
#include "egomotion/velocity_source.hpp"
#include "events/flow_event.hpp"
#include "events/labelled_event.hpp"

namespace imd {

// sqrt((v − mu)ᵀ S⁻¹ (v − mu)) for v = (vx, vy) and the prediction's mean mu and covariance S.
double mahalanobis_distance(double vx, double vy, const FlowPrediction& p);

// The classification stage's options (paper, Section III-D), with imd's defaults.
struct ClassifierOptions {
  double threshold = 4;        // T
  bool time_aligned = true;    // predict from the velocity averaged over each event's fit span
  bool fit_covariance = true;  // add each event's fit covariance to the predicted one
  // Span ends are rounded down to this grid, so that events share predictions (a model's
  // prediction costs far more than a distance).
  double step_s = 0.005;
  // The paper: the latest sample's prediction alone, T = 4.
  static ClassifierOptions paper() { return {4, false, false, 0.005}; }
  // Throws std::invalid_argument naming the first impossible option.
  void validate() const;
};

// Labels flow events ego-motion or independent motion against an ego-motion model.
class MahalanobisClassifier {
 public:
  // `model` must outlive the classifier. Throws std::invalid_argument for impossible options.
  MahalanobisClassifier(const FlowPredictor& model, const ClassifierOptions& options);
  // The robot's velocity from now on (until the next call), in time order.
  void push_velocity(const VelocitySample& v);
  // Appends one LabelledEvent per flow event; before any velocity, distances are infinite and
  // nothing is labelled independent.
  void process(std::span<const FlowEvent> flow, std::vector<LabelledEvent>& out);
  // The prediction for a flow event as the classifier makes it (none before any velocity).
  std::optional<FlowPrediction> prediction(const FlowEvent& f);
  const ClassifierOptions& options() const { return options_; }  // as given

 private:
  const FlowField& field_for(const FlowEvent& f);
  const FlowPredictor& model_;
  ClassifierOptions options_;
  std::int64_t step_us_;
  // The grid starts at the first velocity sample, so that the labels do not depend on where
  // the clock's zero is.
  std::int64_t grid_origin_ = 0;
  VelocityHistory history_;
  FlowField latest_;  // the latest sample's field (the paper's rule, without time alignment)
  // Time-aligned fields of the current step, by the span's length in steps.
  std::int64_t cached_step_ = INT64_MIN;
  std::unordered_map<std::int64_t, FlowField> cache_;
};

}  // namespace imd
