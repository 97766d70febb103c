#include "eval/flow_quality.hpp"

#include <cmath>

#include "eval/quantile.hpp"

namespace imd {

void FlowQualityMeter::add(ImageVelocity estimate, ImageVelocity truth, EventLabel label) {
  ++flow_events_;
  const double speed = std::hypot(truth.vx, truth.vy);
  if (speed < min_speed_) return;
  const auto error = static_cast<float>(std::hypot(estimate.vx - truth.vx, estimate.vy - truth.vy) / speed);
  (label == EventLabel::object ? object_ : background_).push_back(error);
}

FlowQuality FlowQualityMeter::result() const {
  FlowQuality q;
  q.flow_events = flow_events_;
  q.background = background_.size();
  q.object = object_.size();
  q.background_median_error = quantile(background_, 0.5);
  q.object_median_error = quantile(object_, 0.5);
  q.background_p90_error = quantile(background_, 0.9);
  q.object_p90_error = quantile(object_, 0.9);
  return q;
}

}  // namespace imd
