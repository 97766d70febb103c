#include "pipeline/independent_motion_pipeline.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

namespace imd {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

IndependentMotionPipeline::IndependentMotionPipeline(std::unique_ptr<CornerDetector> corners, SensorGeometry geometry,
                                                     const TrackerParameters& tracker, std::unique_ptr<FlowPredictor> model,
                                                     const ClassifierOptions& classifier)
    : corners_(std::move(corners)), tracker_(geometry, tracker), model_(std::move(model)),
      classifier_(model_ ? *model_ : throw std::invalid_argument("pipeline: no ego-motion model"), classifier) {
  if (!corners_) throw std::invalid_argument("pipeline: no corner detector");
}

void IndependentMotionPipeline::push_velocity(VelocitySample s) {
  if (static_cast<int>(s.v.size()) != model_->input_dimensions())
    throw std::invalid_argument("pipeline: a velocity sample of " + std::to_string(s.v.size()) + " values, the model takes " +
                                std::to_string(model_->input_dimensions()));
  schedule_.push(std::move(s));
}

void IndependentMotionPipeline::process(EventSpan events, std::vector<LabelledEvent>& out) {
  corner_events_.clear();
  auto start = std::chrono::steady_clock::now();
  corners_->process(events, corner_events_);
  statistics_.corner_seconds += seconds_since(start);
  const std::size_t first = out.size();
  schedule_.run(
      corner_events_,
      [&](std::span<const CornerEvent> run) {
        flow_.clear();
        start = std::chrono::steady_clock::now();
        tracker_.process(run, flow_);
        statistics_.tracking_seconds += seconds_since(start);
        if (flow_hook_) flow_hook_(flow_);
        start = std::chrono::steady_clock::now();
        classifier_.process(flow_, out);
        statistics_.classification_seconds += seconds_since(start);
      },
      [&](const VelocitySample& v) { apply(v); });
  statistics_.events += events.size();
  statistics_.corner_events = tracker_.statistics().corner_events;
  statistics_.flow_events = tracker_.statistics().flow_events;
  for (std::size_t i = first; i < out.size(); ++i) statistics_.independent_events += out[i].independent;
}

void IndependentMotionPipeline::finish() {
  schedule_.finish([&](const VelocitySample& v) { apply(v); });
}

void IndependentMotionPipeline::apply(const VelocitySample& v) {
  ++statistics_.velocity_samples;
  tracker_.advance_to(v.t);
  const auto start = std::chrono::steady_clock::now();
  classifier_.push_velocity(v);
  statistics_.classification_seconds += seconds_since(start);
}

}  // namespace imd
