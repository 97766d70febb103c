#include "eval/flow_quality.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

namespace {

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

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
