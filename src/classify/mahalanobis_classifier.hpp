#pragma once
// Independent-motion classification (paper, Section III-D): each flow event's velocity against
// the flow the ego-motion model predicts for the robot's current velocity; the Mahalanobis
// distance d = sqrt((v − mu)ᵀ S⁻¹ (v − mu)) above T labels it independent motion.

#include <span>
#include <vector>

#include "egomotion/egomotion_model.hpp"
#include "egomotion/velocity_source.hpp"
#include "events/flow_event.hpp"
#include "events/labelled_event.hpp"

namespace imd {

double mahalanobis_distance(double vx, double vy, const FlowPrediction& p);

class MahalanobisClassifier {
 public:
  MahalanobisClassifier(const EgoMotionModel& model, double threshold);
  // The robot's velocity from now on (until the next call); the prediction is made once here.
  void set_velocity(const std::vector<double>& velocity);
  // Appends one LabelledEvent per flow event; before any velocity, distances are infinite and
  // nothing is labelled independent.
  void process(std::span<const FlowEvent> flow, std::vector<LabelledEvent>& out) const;
  const FlowPrediction* prediction() const { return has_prediction_ ? &prediction_ : nullptr; }

 private:
  const EgoMotionModel& model_;
  double threshold_;
  FlowPrediction prediction_;
  bool has_prediction_ = false;
};

}  // namespace imd
