#pragma once
// The whole method as one streaming stage (paper, Fig. 1): events -> corners -> tracked flow ->
// labelled ego-motion or independent motion. Feed event packets and velocity samples as they
// arrive, in time order, and get the labelled flow events of each packet back at once, so a
// robot can run it live; a recording is the same calls in a loop. Memory is bounded: the
// corner surface, the live clusters and the velocity samples not yet reached.

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "classify/mahalanobis_classifier.hpp"
#include "corners/corner_detector.hpp"
#include "egomotion/flow_predictor.hpp"
#include "events/labelled_event.hpp"
#include "events/object_track.hpp"
#include "events/segmented_event.hpp"
#include "events/sensor_geometry.hpp"
#include "objects/object_segmenter.hpp"
#include "parallel/worker_pool.hpp"
#include "pipeline/load_shedder.hpp"
#include "pipeline/velocity_schedule.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd {

// What a pipeline has done so far.
struct PipelineStatistics {
  std::uint64_t events = 0;              // events fed
  std::uint64_t corner_events = 0;       // of those, corners
  std::uint64_t flow_events = 0;         // corner events given a velocity (each labelled)
  std::uint64_t independent_events = 0;  // flow events labelled independent motion
  std::uint64_t velocity_samples = 0;    // velocity samples applied
  // Under the latency budget (pipeline/load_shedder.hpp):
  std::uint64_t shed_events = 0;     // events left out of the corner stage
  std::uint64_t thinned_events = 0;  // events whose object stage was thinned (level eighth)
  std::uint64_t passed_events = 0;   // events left out of the object stage too (level whole)
  std::uint64_t shed_packets = 0;    // packets run at any level but full
  // Time spent in the corner stage, seconds of wall clock.
  double corner_seconds = 0;
  double tracking_seconds = 0;        // in tracking, s
  double classification_seconds = 0;  // in classification, s
  double object_seconds = 0;          // in the object stage (set_objects), s
  double shed_seconds = 0;            // in the cheap path of shed packets, s
};

// What a packet gives: the labelled flow events (corner level) and, with set_objects, a label
// and object for every event of the packet, in order, and the objects' rows (objects.csv).
struct PipelineOutput {
  std::vector<LabelledEvent> flow;     // one per flow event
  std::vector<SegmentedEvent> events;  // one per input event (set_objects)
  std::vector<ObjectTrack> objects;    // one per live track per report period (set_objects)
  ShedLevel shed_level = ShedLevel::full;  // live: the call's shed level (one per packet)
  std::uint64_t shed_events = 0;           // live: the call's events left out of the corner stage
  // Empties all three and the counts, for the next packet.
  void clear() {
    flow.clear();
    events.clear();
    objects.clear();
    shed_level = ShedLevel::full;
    shed_events = 0;
  }
};

// The whole method as one streaming stage: events and velocity samples in, labelled flow events out.
class IndependentMotionPipeline {
 public:
  // Takes the corner stage and the model; throws std::invalid_argument without either, or for
  // impossible tracker or classifier parameters.
  IndependentMotionPipeline(std::unique_ptr<CornerDetector> corners, SensorGeometry geometry, const TrackerParameters& tracker,
                            std::unique_ptr<FlowPredictor> model, const ClassifierOptions& classifier);
  IndependentMotionPipeline(const IndependentMotionPipeline&) = delete;
  IndependentMotionPipeline& operator=(const IndependentMotionPipeline&) = delete;

  // The robot's velocity at time s.t (same clock as the events), as many values as the model
  // takes. It applies to the events after s.t; one that arrives late applies from now on.
  void push_velocity(VelocitySample s);
  // Appends a LabelledEvent for each event of the packet that becomes a flow event. A large
  // packet is run in chunks with the stages overlapped (see set_overlap); the labels are the
  // same either way and all are returned by this call. Throws std::invalid_argument, before
  // anything of the packet is run, if an event lies outside the sensor.
  void process(EventSpan events, std::vector<LabelledEvent>& out);
  // The same, and with set_objects every event's label and the objects' rows appended to `out`:
  // an event's label is decided ObjectParameters::label_delay_s (30 ms) of event time after it,
  // so each call appends the labels of the events up to that long before its last (with
  // set_deferred, before its held-back chunk), in input order, and finish(out) the rest.
  void process(EventSpan events, PipelineOutput& out);
  // Live, with set_latency_budget: the packet runs fully, or with part of its work shed where
  // it would otherwise be labelled later than the budget after `handed_over` (when the driver
  // handed it over: its events arrived up to a driver's period before), at the level
  // pipeline/load_shedder.hpp's rule picks. A shed packet's velocity samples still apply, and
  // with set_objects each of its events is still labelled, in order; its level and events
  // left out of the corner stage are in out.shed_level and out.shed_events and in the
  // statistics, and corner_events() holds one record per event. Without a budget,
  // process(events, out).
  void process(EventSpan events, PipelineOutput& out, std::chrono::steady_clock::time_point handed_over);
  // On (budget_s > 0) or off (0, the default): live mode, for process(events, out, handed_over).
  // Throws std::invalid_argument for a budget outside (0, 10] s, std::logic_error with
  // set_deferred (a held-back chunk would be labelled a packet late).
  void set_latency_budget(double budget_s);
  // The live mode's rule and its prediction; nullptr without a budget.
  const LoadShedder* load_shedder() const { return shedder_ ? &*shedder_ : nullptr; }
  // On: every event is labelled and the moving objects tracked (the object stage,
  // objects/object_segmenter.hpp), before the first packet. Then process(events, out) with a
  // vector of flow labels alone throws std::logic_error.
  void set_objects(const ObjectParameters& parameters);
  // On (default): the corners of a packet's next chunk are found on a second thread while this
  // one tracks and classifies the chunk before. Off: one stage after the other.
  void set_overlap(bool on) { overlap_ = on; }
  // On (off by default): the overlap runs on across calls. An overlapped packet's last chunk is
  // held back: its corners are found in this call, its tracking and classification run beside
  // the next packet's first chunk, and its labels are appended by the next process() or by
  // finish(out). Nothing then runs alone at a packet's edges (measured: see docs/benchmarks.md).
  // The labels, concatenated, are the same as without it where each velocity sample is pushed
  // before the call that hands in the events after it (as from a recording); one pushed later
  // still reaches the held-back chunk at its time. Not with a flow hook, whose per-packet truth
  // the held-back chunk would miss: std::logic_error.
  void set_deferred(bool on);
  // Hands out the velocity samples after the last event (end of a recording), and appends the
  // held-back chunk's labels (set_deferred).
  void finish(std::vector<LabelledEvent>& out);
  // As finish(out), with the held-back chunk's events and the last period's objects.
  void finish(PipelineOutput& out);
  // As finish(out) where no labels are held back; throws std::logic_error if some are, or with
  // the object stage on.
  void finish();

  // The last packet's corner events, one per input event (to pair the labels with per-event truth);
  // inside the flow hook, those of the packet so far. With set_deferred, a call's labels may
  // belong to the packet before too.
  std::span<const CornerEvent> corner_events() const { return std::span<const CornerEvent>(corner_events_).first(corner_events_ready_); }
  const PipelineStatistics& statistics() const { return statistics_; }  // so far
  // The object stage's, with set_objects (else nullptr).
  const ObjectStatistics* object_statistics() const { return objects_ ? &objects_->statistics() : nullptr; }
  int input_dimensions() const { return model_->input_dimensions(); }   // the model's: values per velocity sample
  // The flow events of a packet pass through this, if set, between tracking and classification
  // (an evaluation's oracle replaces their velocities with the truth).
  void set_flow_hook(std::function<void(std::span<FlowEvent>)> hook);

 private:
  // A velocity sample's time is reached: idle clusters expire, the prediction changes.
  void apply(const VelocitySample& v);
  // Tracking and classification of corner events, and the velocity samples among them.
  // fit_every: the object stage's thinning (ShedWork).
  void run_downstream(std::span<const CornerEvent> corners, PipelineOutput& out, std::uint32_t fit_every = 1);
  void process_overlapped(EventSpan events, PipelineOutput& out);
  // The held-back chunk, tracked and classified (nothing if none is held back).
  void run_held_back(PipelineOutput& out);
  void count_labels(const PipelineOutput& out, std::size_t first);
  // A packet shed under the latency budget at `level` (not full): its velocity samples, and
  // the object stage as the level has it.
  void shed(EventSpan events, ShedLevel level, PipelineOutput& out);
  // Throws std::invalid_argument if an event lies outside the sensor.
  void check_inside(EventSpan events) const;

  SensorGeometry geometry_;
  bool overlap_ = true;
  std::unique_ptr<WorkerPool> overlap_workers_;  // this thread and the corners' thread, once needed
  std::vector<CornerEvent> chunk_corners_[2];    // a one-thread corner stage's chunk, while the other is tracked
  bool deferred_ = false;
  // With deferred_: the last packet's last chunk, not yet tracked, in previous_corner_events_
  // once the next packet has begun.
  std::span<const CornerEvent> held_back_;
  std::unique_ptr<CornerDetector> corners_;
  CornerTracker tracker_;
  std::unique_ptr<FlowPredictor> model_;
  MahalanobisClassifier classifier_;  // refers to *model_
  std::optional<ObjectSegmenter> objects_;
  std::optional<LoadShedder> shedder_;  // live mode
  // A shed level's subsample for the corner stage, and its corners; events fed at shed levels
  // so far (the subsample is every k-th of the stream).
  EventBuffer sampled_;
  std::vector<CornerEvent> sampled_corners_;
  std::uint64_t shed_counter_ = 0;
  // The last live run's end and size, for the caller's time between runs.
  std::chrono::steady_clock::time_point last_run_end_;
  std::size_t last_run_events_ = 0;
  std::uint64_t live_runs_ = 0;
  std::function<void(std::span<FlowEvent>)> flow_hook_;
  VelocitySchedule schedule_;
  std::vector<CornerEvent> corner_events_, previous_corner_events_;
  std::size_t corner_events_ready_ = 0;  // of corner_events_, the packet's that the corner stage has finished
  std::vector<FlowEvent> flow_;
  PipelineStatistics statistics_;
};

}  // namespace imd
