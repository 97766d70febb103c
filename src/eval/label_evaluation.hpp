#pragma once
// Independent-motion labels scored against a recording's ground truth, its per-event labels or
// (as the paper did) its object ROI: precision and recall as T sweeps (Fig. 5), box IoU and
// detection rate per window, the mean distance over time (Fig. 4) and the x of the events
// labelled independent over time (Fig. 7). What `imd eval` and the Python package compute;
// the command adds the files and figures.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/distance_timeline.hpp"
#include "eval/even_sample.hpp"
#include "eval/precision_recall.hpp"
#include "eval/window_detection.hpp"
#include "events/event_stream.hpp"
#include "events/ground_truth.hpp"
#include "events/labelled_event.hpp"
#include "io/event_array_format.hpp"
#include "io/recording.hpp"

namespace imd {

// What imd eval measures over (its --window, --bin and --roi).
struct LabelEvaluationOptions {
  std::int64_t window_us = 10000;  // of the IoU and detection rate
  std::int64_t bin_us = 50000;     // of the distance over time
  bool roi = false;                // positives: events inside the object's box (roi.txt), not labels.imdarr
  // Throws std::invalid_argument if a window or bin is not positive.
  void validate() const;
};

// An event labelled independent, for Fig. 7 (its x over time).
struct IndependentPoint {
  std::int64_t t;  // µs
  int x;           // its column
  bool object;     // truly the object's (a true positive)
};

// An evaluation's results: the figures of eval.json and the data behind its plots.
struct LabelEvaluation {
  PrCurve curve;                           // precision against recall as T sweeps
  WindowDetectionSummary window_summary;   // mean IoU, detection rate, false alarms
  std::vector<DetectionWindow> windows;    // per window: the boxes and their IoU
  std::vector<DistanceBin> bins;           // mean distance over time (Fig. 4)
  std::vector<IndependentPoint> independent;  // evenly thinned to 20,000
  SensorGeometry geometry;                 // the recording's sensor
  LabelEvaluationOptions options;          // as given
  // flow_events, positives, average_precision, precision_at_recall, interpolated_precision
  // and windows: the figures of eval.json.
  nlohmann::json summary() const;
};

// Scores a run's labelled events against a recording's truth, fed in pieces (what imd eval does).
class LabelEvaluator {
 public:
  // Throws std::runtime_error naming the recording's file that is missing.
  LabelEvaluator(const std::string& recording, const LabelEvaluationOptions& options);
  ~LabelEvaluator();
  // The labelled events, in order, of a run on the recording's events (`source` names them in
  // messages). Throws std::runtime_error if one is not among the recording's events.
  void add(std::span<const LabelledEvent> labelled, const std::string& source);
  // The results, once every labelled event has been added.
  LabelEvaluation finish();

 private:
  class RecordingTruth;
  LabelEvaluationOptions options_;
  std::unique_ptr<RecordingTruth> truth_;
  PrecisionRecall pr_;
  WindowDetection windows_;
  DistanceTimeline timeline_;
  EvenSample<IndependentPoint> independent_;
  std::uint64_t index_ = 0;
};

}  // namespace imd
