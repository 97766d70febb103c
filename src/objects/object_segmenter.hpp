#pragma once
// The object stage: every event labelled ego-motion or independent motion, and the moving
// objects tracked. Each event's own evidence (its normal flow against the ego-motion model's
// prediction at its pixel; an independent flow event's label too, if weighted) is counted on a
// grid over a sliding window; where it is dense, cells become blobs, blobs become tracks; an event
// is independent when it lies in a confirmed track's box. An event's label is decided
// label_delay_s after it (at the first refresh then), so that a track confirmed meanwhile
// labels the events that confirmed it: each call returns the labels decided during it, in
// event order, and finish() the rest.

#include <cstdint>
#include <span>
#include <vector>

#include "egomotion/flow_field.hpp"
#include "events/corner_event.hpp"
#include "events/labelled_event.hpp"
#include "events/object_track.hpp"
#include "events/segmented_event.hpp"
#include "events/sensor_geometry.hpp"
#include "objects/normal_flow.hpp"
#include "objects/object_parameters.hpp"
#include "objects/object_tracker.hpp"
#include "objects/support_grid.hpp"

namespace imd {

// What the object stage has done so far.
struct ObjectStatistics {
  std::uint64_t events = 0;            // events labelled
  std::uint64_t evidence_events = 0;   // of those, with evidence of independent motion
  std::uint64_t independent_events = 0;  // of those, labelled independent
  std::uint64_t tracks = 0;            // tracks started
};

class ObjectSegmenter {
 public:
  // Throws std::invalid_argument for impossible parameters.
  ObjectSegmenter(SensorGeometry geometry, const ObjectParameters& parameters);
  // The ego-motion model's flow field from now on (none before the first: no evidence).
  void set_prediction(const FlowField& field);
  // Takes `events` and appends a SegmentedEvent for each event, this call's or an earlier one's,
  // whose label is decided meanwhile (all events up to label_delay_s before the last), in
  // order; `labels` are the classifier's labels of some of those events (a subsequence, in
  // order). Rows of objects.csv go to `objects` for each report period whose events are all
  // labelled.
  // Under load (IndependentMotionPipeline's latency budget), the normal flow is fitted for one
  // event in fit_every, whose evidence then weighs fit_every: the grid's sums stay about what
  // they are, for a fraction of the fits, the stage's main cost. Every event still counts in
  // the grid and writes the normal flow's surfaces.
  void process(std::span<const CornerEvent> events, std::span<const LabelledEvent> labels, std::vector<SegmentedEvent>& out,
               std::vector<ObjectTrack>& objects, std::uint32_t fit_every = 1);
  // As process() for events shed whole: they add no evidence and touch no surface, so nothing
  // is left to wait for, and they and the events still waiting are labelled at once from the
  // blobs as they stand (a grid lookup each). Without evidence the blobs fade within the support
  // window, so a long shed span is labelled ego-motion.
  void pass(std::span<const CornerEvent> events, std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects);
  // Labels the events still waiting and reports their periods, as if time went on without
  // events (nothing if no event came).
  void finish(std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects);
  const ObjectStatistics& statistics() const { return statistics_; }
  const ObjectParameters& parameters() const { return parameters_; }

 private:
  // Evidence weight of one event: its normal flow's departure from the prediction, and its label.
  // With `fit` false, the normal flow is not fitted (its surfaces are written); its evidence weighs `weight`.
  float evidence(const Event& e, const LabelledEvent* label, bool fit = true, float weight = 1);
  void step_to(std::int64_t t, std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects);
  // Labels the waiting events of time <= r − label_delay_s.
  void decide_until(std::int64_t r, std::vector<SegmentedEvent>& out);
  // One event's label from the blobs as they stand.
  void label(const Event& e, int cell, std::vector<SegmentedEvent>& out);
  struct Pending {
    Event event;
    int cell;
  };
  // Events not yet labelled, in time order: pending_[pending_first_, end) (a vector compacted now
  // and then: cheaper per event than a deque).
  std::vector<Pending> pending_;
  std::size_t pending_first_ = 0;

  ObjectParameters parameters_;
  NormalFlowEstimator normal_flow_;
  SupportGrid grid_;
  ObjectTracker tracker_;
  FlowField field_;
  bool has_field_ = false;
  std::int64_t refresh_us_, report_us_, delay_us_;
  bool started_ = false;
  std::uint64_t thinned_ = 0;  // events seen with fit_every > 1: every fit_every-th is fitted
  std::int64_t next_refresh_ = 0, next_report_ = 0, last_t_ = 0;
  ObjectStatistics statistics_;
};

}  // namespace imd
