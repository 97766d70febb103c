#pragma once
// A run's labels of every event (event_labels.imdarr: 0 ego-motion, 1 independent, one per
// input event in input order) scored against the recording's truth (labels.imdarr, or roi.txt
// with `roi`) over all its events, what `imd eval` reports beside its corner-level figures:
//
// - per event: precision, recall, F1 and IoU (eval/event_scores.hpp);
// - per window (10 and 30 ms): the box of the events labelled independent against the box of the
//   truth's object events, a window a success at IoU >= 0.5 (eval/window_detection.hpp), and the
//   false-alarm windows: windows without any object event holding an independent label, as a
//   fraction of the windows without the object;
// - with the run's tracks (objects.csv): the true objects (objects.txt, else roi.txt as object 1)
//   matched to the confirmed tracks period by period (eval/object_matching.hpp): success rate,
//   misses, false tracks, identity switches, each also per 10 s of recording; and with the run's
//   per-event track ids (event_objects.imdarr) the window success per object: its events' box
//   against the box of the events given the track matched to it (its latest match in the window).
//
// A run without event_labels.imdarr can be scored from its flow labels ("corner labels only"):
// each labelled flow event's label at its event's index, every other event 0.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/event_scores.hpp"
#include "eval/object_matching.hpp"
#include "eval/window_detection.hpp"

namespace imd {

struct DenseEvaluationInputs {
  std::string recording;       // the recording folder (events, labels.imdarr or roi.txt, objects.txt, object_ids.imdarr)
  bool roi = false;            // truth: events inside roi.txt's box, not labels.imdarr
  std::string event_labels;    // event_labels.imdarr; "" to take the flow labels of `labelled` instead
  std::string labelled;        // labelled.imdlab, for that fallback
  std::string event_objects;   // event_objects.imdarr, or ""
  std::string tracks;          // objects.csv, or ""
  std::vector<std::int64_t> windows_us = {10000, 30000};
};

// The window figures on the dense labels, for one window length.
struct DenseWindowScores {
  std::int64_t window_us = 0;
  WindowDetectionSummary summary;         // windows, object_windows, detected_windows, mean_iou, false_alarm_windows
  std::uint64_t background_windows = 0;   // windows without an object event
  double success_rate = 0;                // detected_windows / object_windows
  double false_alarm_rate = 0;            // false_alarm_windows / background_windows
  std::vector<DetectionWindow> windows;
};

// Per-object window success: each true object's box per window against its matched track's.
struct ObjectWindowScores {
  std::int64_t window_us = 0;
  std::uint64_t object_windows = 0, detected_windows = 0;  // (object, window) pairs with its events; of those, IoU >= 0.5
  double mean_iou = 0, success_rate = 0;
};

struct ObjectEvaluation {
  std::string truth_file;   // objects.txt or roi.txt
  std::string tracks_file;  // objects.csv
  ObjectMatching matching;
  std::vector<ObjectWindowScores> windows;  // empty without event_objects.imdarr
};

struct DenseEvaluation {
  std::string source;       // "event_labels" or "flow_labels"
  std::string labels_file;  // the file the labels came from
  std::string event_objects_file;  // "" when none
  EventScores scores;
  std::vector<DenseWindowScores> windows;
  std::int64_t first_t = 0, last_t = 0;  // µs: the recording's first and last event
  std::optional<ObjectEvaluation> objects;  // with tracks and a truth of objects
  double duration_s() const { return static_cast<double>(last_t - first_t) * 1e-6; }
  // eval.json's "events", "event_windows" and (with tracks) "objects".
  nlohmann::json summary() const;
};

// Throws FormatError or std::runtime_error naming the file: a per-event array whose count is not
// the recording's event count, a label that is not 0 or 1, a labelled event not among the
// recording's events, a missing truth file, a malformed objects.csv or objects.txt.
DenseEvaluation evaluate_dense_labels(const DenseEvaluationInputs& inputs);

}  // namespace imd
