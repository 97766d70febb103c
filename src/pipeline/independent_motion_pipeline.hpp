#pragma once
// The whole method as one streaming stage (paper, Fig. 1): events -> corners -> tracked flow ->
// labelled ego-motion or independent motion. Feed event packets and velocity samples as they
// arrive, in time order, and get the labelled flow events of each packet back at once, so a
// robot can run it live; a recording is the same calls in a loop. Memory is bounded: the
// corner surface, the live clusters and the velocity samples not yet reached.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "classify/mahalanobis_classifier.hpp"
#include "corners/corner_detector.hpp"
#include "egomotion/flow_predictor.hpp"
#include "events/labelled_event.hpp"
#include "events/sensor_geometry.hpp"
#include "pipeline/velocity_schedule.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd {

struct PipelineStatistics {
  std::uint64_t events = 0, corner_events = 0, flow_events = 0, independent_events = 0, velocity_samples = 0;
  // Time spent in each stage, seconds of wall clock.
  double corner_seconds = 0, tracking_seconds = 0, classification_seconds = 0;
};

class IndependentMotionPipeline {
 public:
  IndependentMotionPipeline(std::unique_ptr<CornerDetector> corners, SensorGeometry geometry, const TrackerParameters& tracker,
                            std::unique_ptr<FlowPredictor> model, const ClassifierOptions& classifier);
  IndependentMotionPipeline(const IndependentMotionPipeline&) = delete;
  IndependentMotionPipeline& operator=(const IndependentMotionPipeline&) = delete;

  // The robot's velocity at time s.t (same clock as the events), as many values as the model
  // takes. It applies to the events after s.t; one that arrives late applies from now on.
  void push_velocity(VelocitySample s);
  // Appends a LabelledEvent for each event of the packet that becomes a flow event.
  void process(EventSpan events, std::vector<LabelledEvent>& out);
  // Hands out the velocity samples after the last event (end of a recording).
  void finish();

  // The last packet's corner events, one per input event (to pair the labels with per-event truth).
  std::span<const CornerEvent> corner_events() const { return corner_events_; }
  const PipelineStatistics& statistics() const { return statistics_; }
  int input_dimensions() const { return model_->input_dimensions(); }
  // The flow events of a packet pass through this, if set, between tracking and classification
  // (an evaluation's oracle replaces their velocities with the truth).
  void set_flow_hook(std::function<void(std::span<FlowEvent>)> hook) { flow_hook_ = std::move(hook); }

 private:
  // A velocity sample's time is reached: idle clusters expire, the prediction changes.
  void apply(const VelocitySample& v);
  std::unique_ptr<CornerDetector> corners_;
  CornerTracker tracker_;
  std::unique_ptr<FlowPredictor> model_;
  MahalanobisClassifier classifier_;  // refers to *model_
  std::function<void(std::span<FlowEvent>)> flow_hook_;
  VelocitySchedule schedule_;
  std::vector<CornerEvent> corner_events_;
  std::vector<FlowEvent> flow_;
  PipelineStatistics statistics_;
};

}  // namespace imd
