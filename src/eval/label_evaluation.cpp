#include "eval/label_evaluation.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "io/event_files.hpp"

namespace imd {

void LabelEvaluationOptions::validate() const {
  if (window_us <= 0) throw std::invalid_argument("evaluation window " + std::to_string(window_us) + " µs: must be positive");
  if (bin_us <= 0) throw std::invalid_argument("distance bin " + std::to_string(bin_us) + " µs: must be positive");
}

// Walks the recording's events alongside the labelled events (a subsequence of them, in
// order), saying of each whether it truly belongs to the moving object.
class LabelEvaluator::RecordingTruth {
 public:
  RecordingTruth(const std::string& dir, bool roi) : paths_{dir}, events_(open_recording_events(paths_)), use_roi_(roi) {
    if (roi) {
      rois_ = read_roi_log(paths_.roi());
      // A box holds for the log's period: the smallest gap between two boxes (none: forever).
      for (std::size_t i = 1; i < rois_.size(); ++i)
        if (rois_[i].t > rois_[i - 1].t) roi_period_ = std::min(roi_period_, rois_[i].t - rois_[i - 1].t);
    } else {
      if (!std::filesystem::exists(paths_.labels()))
        throw std::runtime_error(paths_.labels() + ": missing (per-event labels; --roi uses roi.txt instead)");
      labels_ = std::make_unique<EventArrayReader<EventLabel>>(paths_.labels());
    }
  }
  // Whether labelled event `e` is the object's; on_event(event, object) for every recording
  // event up to it.
  template <typename OnEvent>
  bool object(const Event& e, const std::string& source, std::uint64_t index, OnEvent on_event) {
    while (true) {
      if (!next_event()) {
        throw std::runtime_error(source + ": labelled event " + std::to_string(index) + " (t " + std::to_string(e.t) +
                                 " µs) is not in " + paths_.events() + ": not labelled from this recording");
      }
      const bool is_object = object_at(next_ - 1);
      on_event(block_[next_ - 1], is_object);
      if (block_[next_ - 1] == e) return is_object;
    }
  }
  SensorGeometry geometry() const { return events_->info().geometry; }
  template <typename OnEvent>
  void rest(OnEvent on_event) {
    while (next_event()) on_event(block_[next_ - 1], object_at(next_ - 1));
  }

 private:
  bool next_event() {
    if (next_ == count_) {
      count_ = events_->read(block_);
      if (labels_ && labels_->read(std::span(block_labels_).first(count_)) != count_)
        throw std::runtime_error(paths_.labels() + ": ends before the events");
      next_ = 0;
      if (count_ == 0) return false;
    }
    ++next_;
    return true;
  }
  bool object_at(std::size_t i) {
    if (!use_roi_) return block_labels_[i] == EventLabel::object;
    const Event& e = block_[i];
    while (roi_next_ < rois_.size() && rois_[roi_next_].t <= e.t) ++roi_next_;
    return roi_next_ > 0 && e.t - rois_[roi_next_ - 1].t < roi_period_ && rois_[roi_next_ - 1].contains(e.x, e.y);
  }

  RecordingPaths paths_;
  std::unique_ptr<EventStream> events_;
  bool use_roi_;
  std::vector<RegionOfInterest> rois_;
  std::size_t roi_next_ = 0;
  std::int64_t roi_period_ = std::numeric_limits<std::int64_t>::max();
  std::unique_ptr<EventArrayReader<EventLabel>> labels_;
  EventBuffer block_ = EventBuffer(1 << 16);
  std::vector<EventLabel> block_labels_ = std::vector<EventLabel>(1 << 16);
  std::size_t next_ = 0, count_ = 0;
};

LabelEvaluator::LabelEvaluator(const std::string& recording, const LabelEvaluationOptions& options)
    : options_((options.validate(), options)),
      truth_(std::make_unique<RecordingTruth>(recording, options.roi)),
      windows_(options.window_us),
      timeline_(options.bin_us),
      independent_(20000) {}

LabelEvaluator::~LabelEvaluator() = default;

void LabelEvaluator::add(std::span<const LabelledEvent> labelled, const std::string& source) {
  const auto on_event = [&](const Event& e, bool object) { windows_.add_event(e.t, e.x, e.y, object); };
  for (const LabelledEvent& l : labelled) {
    const Event& e = l.flow.event;
    const bool object = truth_->object(e, source, index_++, on_event);
    pr_.add(l.distance, object);
    timeline_.add(e.t, l.distance, object);
    if (l.independent) {
      windows_.add_independent(e.t, e.x, e.y);
      independent_.add({e.t, e.x, object});
    }
  }
}

LabelEvaluation LabelEvaluator::finish() {
  truth_->rest([&](const Event& e, bool object) { windows_.add_event(e.t, e.x, e.y, object); });
  return {pr_.curve(), windows_.summary(), windows_.windows(), timeline_.bins(), independent_.items(), truth_->geometry(), options_};
}

nlohmann::json LabelEvaluation::summary() const {
  // The best precision at recall 0, 0.05, ..., 1 (a curve on a common grid, so that curves of
  // several runs can be averaged).
  nlohmann::json grid = nlohmann::json::array();
  for (int i = 0; i <= 20; ++i) grid.push_back({{"recall", i / 20.0}, {"precision", curve.precision_at_recall(i / 20.0)}});
  const WindowDetectionSummary& w = window_summary;
  return {{"ground_truth", options.roi ? "roi" : "labels"},
          {"flow_events", curve.events},
          {"positives", curve.positives},
          {"average_precision", curve.average_precision},
          {"precision_at_recall",
           {{"0.2", curve.precision_at_recall(0.2)}, {"0.4", curve.precision_at_recall(0.4)}, {"0.6", curve.precision_at_recall(0.6)}}},
          {"interpolated_precision", grid},
          {"windows",
           {{"window_us", options.window_us},
            {"windows", w.windows},
            {"object_windows", w.object_windows},
            {"mean_iou", w.mean_iou},
            {"detection_rate", w.detection_rate},
            {"false_alarm_windows", w.false_alarm_windows}}}};
}

}  // namespace imd
