#include "eval/dense_label_evaluation.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/format_error.hpp"
#include "io/object_tracks_file.hpp"
#include "io/recording.hpp"

namespace imd {

namespace {

constexpr std::size_t kBlock = 1 << 16;

// "10ms" for whole milliseconds, else "N us": eval.json's key of a window length.
std::string window_key(std::int64_t us) { return us % 1000 == 0 ? std::to_string(us / 1000) + "ms" : std::to_string(us) + "us"; }

double per_10s(std::uint64_t count, double seconds) { return seconds > 0 ? static_cast<double>(count) * 10.0 / seconds : 0; }

// A per-event array read alongside the events, block by block; its count must be the events'.
template <typename T>
class AlignedArray {
 public:
  AlignedArray(const std::string& path, const char* what) : path_(path), what_(what), reader_(path), block_(kBlock) {}
  // The next n elements (n <= kBlock); false when the file ends before them.
  bool next(std::size_t n) { return reader_.read(std::span(block_).first(n)) == n; }
  const T& operator[](std::size_t i) const { return block_[i]; }
  const std::string& path() const { return path_; }
  std::uint64_t count() const { return reader_.count(); }
  [[noreturn]] void mismatch(std::uint64_t events, const std::string& events_path) const {
    throw FormatError::in_file(path_, std::to_string(reader_.count()) + " " + what_ + " for the " + std::to_string(events) + " events of " +
                                          events_path + ": not made from this recording");
  }

 private:
  std::string path_;
  const char* what_;
  EventArrayReader<T> reader_;
  std::vector<T> block_;
};

// The labelled flow events of a run, walked beside the recording's events: whether each event is
// the next labelled one (and then its label).
class FlowLabels {
 public:
  explicit FlowLabels(const std::string& path) : path_(path), reader_(path), block_(kBlock) {}
  bool label_of(const Event& e) {
    if (next_ == count_) {
      count_ = reader_.read(block_);
      next_ = 0;
      if (count_ == 0) return false;
    }
    if (!(block_[next_].flow.event == e)) return false;
    ++index_;
    return block_[next_++].independent != 0;
  }
  // Throws when labelled events are left over: they were not among the recording's events.
  void finish(const std::string& events_path) {
    if (next_ == count_) count_ = reader_.read(block_), next_ = 0;
    if (next_ < count_)
      throw std::runtime_error(path_ + ": labelled event " + std::to_string(index_) + " (t " + std::to_string(block_[next_].flow.event.t) +
                               " µs) is not in " + events_path + ": not labelled from this recording");
  }

 private:
  std::string path_;
  EventArrayReader<LabelledEvent> reader_;
  std::vector<LabelledEvent> block_;
  std::size_t next_ = 0, count_ = 0;
  std::uint64_t index_ = 0;
};

// The object's box per period of roi.txt: whether an event lies in the box of its time.
class RoiTruth {
 public:
  explicit RoiTruth(const std::string& path) : rois_(read_roi_log(path)) {
    for (std::size_t i = 1; i < rois_.size(); ++i)
      if (rois_[i].t > rois_[i - 1].t) period_ = std::min(period_, rois_[i].t - rois_[i - 1].t);
  }
  bool object(const Event& e) {
    while (next_ < rois_.size() && rois_[next_].t <= e.t) ++next_;
    return next_ > 0 && e.t - rois_[next_ - 1].t < period_ && rois_[next_ - 1].contains(e.x, e.y);
  }
  const std::vector<RegionOfInterest>& rois() const { return rois_; }

 private:
  std::vector<RegionOfInterest> rois_;
  std::size_t next_ = 0;
  std::int64_t period_ = std::numeric_limits<std::int64_t>::max();
};

// One true object's window boxes against its matched track's, for one window length.
struct ObjectWindows {
  std::uint32_t object;
  std::int64_t window_us;
  WindowDetection detection;
  std::int64_t cached_window = std::numeric_limits<std::int64_t>::min();
  std::uint32_t cached_track = 0;
};

}  // namespace

DenseEvaluation evaluate_dense_labels(const DenseEvaluationInputs& in) {
  const RecordingPaths paths{in.recording};
  const std::string events_path = paths.events();
  auto events = open_recording_events(paths);

  // The truth.
  std::unique_ptr<RoiTruth> roi;
  std::unique_ptr<AlignedArray<EventLabel>> truth_labels;
  std::unique_ptr<AlignedArray<ObjectId>> truth_ids;
  if (in.roi) {
    if (!std::filesystem::exists(paths.roi())) throw std::runtime_error(paths.roi() + ": missing (the object's box, which --roi scores against)");
    roi = std::make_unique<RoiTruth>(paths.roi());
  } else {
    if (!std::filesystem::exists(paths.labels()))
      throw std::runtime_error(paths.labels() + ": missing (per-event labels; --roi uses roi.txt instead)");
    truth_labels = std::make_unique<AlignedArray<EventLabel>>(paths.labels(), "labels");
    if (std::filesystem::exists(paths.object_ids())) truth_ids = std::make_unique<AlignedArray<ObjectId>>(paths.object_ids(), "object ids");
  }

  // The run's labels.
  DenseEvaluation result;
  std::unique_ptr<AlignedArray<EventLabel>> labels;
  std::unique_ptr<FlowLabels> flow_labels;
  if (!in.event_labels.empty()) {
    labels = std::make_unique<AlignedArray<EventLabel>>(in.event_labels, "labels");
    result.source = "event_labels", result.labels_file = in.event_labels;
  } else if (!in.labelled.empty()) {
    flow_labels = std::make_unique<FlowLabels>(in.labelled);
    result.source = "flow_labels", result.labels_file = in.labelled;
  } else {
    throw std::invalid_argument("dense evaluation: neither per-event labels nor labelled flow events given");
  }
  std::unique_ptr<AlignedArray<ObjectId>> track_ids;
  if (!in.event_objects.empty()) {
    track_ids = std::make_unique<AlignedArray<ObjectId>>(in.event_objects, "object ids");
    result.event_objects_file = in.event_objects;
  }

  // The tracks against the true objects' boxes.
  std::vector<std::uint32_t> object_ids;
  if (!in.tracks.empty()) {
    ObjectEvaluation objects;
    objects.tracks_file = in.tracks;
    const std::vector<ObjectTrack> tracks = read_object_tracks(in.tracks);
    std::vector<ObjectBox> boxes;
    if (std::filesystem::exists(paths.objects())) {
      objects.truth_file = paths.objects();
      boxes = read_object_boxes(paths.objects());
    } else if (std::filesystem::exists(paths.roi())) {
      objects.truth_file = paths.roi();
      for (const RegionOfInterest& r : read_roi_log(paths.roi())) boxes.push_back({1, r});
    } else {
      throw std::runtime_error(in.recording + ": neither objects.txt nor roi.txt, which the tracks of " + in.tracks + " are scored against");
    }
    objects.matching = match_objects(boxes, tracks);
    for (const ObjectMatchSummary& s : objects.matching.objects) object_ids.push_back(s.object);
    result.objects = std::move(objects);
  }

  std::vector<WindowDetection> windows;
  for (const std::int64_t w : in.windows_us) windows.emplace_back(w);
  std::vector<ObjectWindows> object_windows;
  if (result.objects && track_ids)
    for (const std::int64_t w : in.windows_us)
      for (const std::uint32_t id : object_ids) object_windows.push_back({id, w, WindowDetection(w)});

  EventBuffer block(kBlock);
  std::uint64_t done = 0;
  bool first = true;
  // The events left unread, counted, for the message of an array that ends before them.
  const auto count_rest = [&] {
    std::uint64_t n = done;
    while (const std::size_t k = events->read(block)) n += k;
    return n;
  };
  while (const std::size_t n = events->read(block)) {
    if (truth_labels && !truth_labels->next(n)) truth_labels->mismatch(count_rest() + n, events_path);
    if (truth_ids && !truth_ids->next(n)) truth_ids->mismatch(count_rest() + n, events_path);
    if (labels && !labels->next(n)) labels->mismatch(count_rest() + n, events_path);
    if (track_ids && !track_ids->next(n)) track_ids->mismatch(count_rest() + n, events_path);
    if (first) result.first_t = block[0].t, first = false;
    result.last_t = block[n - 1].t;
    for (std::size_t i = 0; i < n; ++i) {
      const Event& e = block[i];
      const bool truth = roi ? roi->object(e) : (*truth_labels)[i] == EventLabel::object;
      bool label;
      if (labels) {
        const auto v = static_cast<unsigned>((*labels)[i]);
        if (v > 1) throw FormatError::at_index(labels->path(), done + i, "label " + std::to_string(v) + ", expected 0 or 1");
        label = v == 1;
      } else {
        label = flow_labels->label_of(e);
      }
      result.scores.add(truth, label);
      for (WindowDetection& w : windows) {
        w.add_event(e.t, e.x, e.y, truth);
        if (label) w.add_independent(e.t, e.x, e.y);
      }
      if (object_windows.empty()) continue;
      const std::uint32_t object = truth_ids ? static_cast<std::uint32_t>((*truth_ids)[i]) : truth ? 1u : 0u;
      const auto track = static_cast<std::uint32_t>((*track_ids)[i]);
      for (ObjectWindows& o : object_windows) {
        o.detection.add_event(e.t, e.x, e.y, object == o.object);
        if (track == 0) continue;
        // Windows start where WindowDetection starts them: at the first event's time rounded down.
        const std::int64_t origin = result.first_t - result.first_t % o.window_us;
        const std::int64_t k = (e.t - origin) / o.window_us;
        if (k != o.cached_window) {
          o.cached_window = k;
          o.cached_track = result.objects->matching.track_for(o.object, origin + k * o.window_us, origin + (k + 1) * o.window_us);
        }
        if (track == o.cached_track) o.detection.add_independent(e.t, e.x, e.y);
      }
    }
    done += n;
  }
  for (const auto* a : {truth_labels.get(), labels.get()})
    if (a && a->count() != done) a->mismatch(done, events_path);
  for (const auto* a : {truth_ids.get(), track_ids.get()})
    if (a && a->count() != done) a->mismatch(done, events_path);
  if (flow_labels) flow_labels->finish(events_path);

  for (std::size_t j = 0; j < windows.size(); ++j) {
    DenseWindowScores s;
    s.window_us = in.windows_us[j];
    s.summary = windows[j].summary();
    s.background_windows = s.summary.windows - s.summary.object_windows;
    s.success_rate = s.summary.detection_rate;
    s.false_alarm_rate = s.background_windows ? static_cast<double>(s.summary.false_alarm_windows) / static_cast<double>(s.background_windows) : 0;
    s.windows = windows[j].windows();
    result.windows.push_back(std::move(s));
  }
  if (result.objects && track_ids)
    for (const std::int64_t w : in.windows_us) {
      ObjectWindowScores s;
      s.window_us = w;
      double iou_sum = 0;
      for (const ObjectWindows& o : object_windows) {
        if (o.window_us != w) continue;
        const WindowDetectionSummary d = o.detection.summary();
        s.object_windows += d.object_windows, s.detected_windows += d.detected_windows;
        iou_sum += d.mean_iou * static_cast<double>(d.object_windows);
      }
      if (s.object_windows) {
        s.mean_iou = iou_sum / static_cast<double>(s.object_windows);
        s.success_rate = static_cast<double>(s.detected_windows) / static_cast<double>(s.object_windows);
      }
      result.objects->windows.push_back(s);
    }
  return result;
}

nlohmann::json DenseEvaluation::summary() const {
  const EventScores& s = scores;
  nlohmann::json j;
  j["events"] = {{"source", source},
                 {"labels", labels_file},
                 {"events", s.events},
                 {"positives", s.positives},
                 {"labelled", s.labelled},
                 {"true_positives", s.true_positives},
                 {"false_positives", s.false_positives()},
                 {"false_negatives", s.false_negatives()},
                 {"precision", s.precision()},
                 {"recall", s.recall()},
                 {"f1", s.f1()},
                 {"iou", s.iou()}};
  nlohmann::json w = nlohmann::json::object();
  for (const DenseWindowScores& d : windows)
    w[window_key(d.window_us)] = {{"window_us", d.window_us},
                                  {"windows", d.summary.windows},
                                  {"object_windows", d.summary.object_windows},
                                  {"detected_windows", d.summary.detected_windows},
                                  {"success_rate", d.success_rate},
                                  {"mean_iou", d.summary.mean_iou},
                                  {"background_windows", d.background_windows},
                                  {"false_alarm_windows", d.summary.false_alarm_windows},
                                  {"false_alarm_rate", d.false_alarm_rate}};
  j["event_windows"] = w;
  if (objects) {
    const ObjectMatching& m = objects->matching;
    const double seconds = duration_s();
    nlohmann::json per_object = nlohmann::json::array();
    for (const ObjectMatchSummary& o : m.objects)
      per_object.push_back({{"id", o.object},
                            {"present_periods", o.present_periods},
                            {"matched_periods", o.matched_periods},
                            {"success_rate", o.success_rate},
                            {"misses", o.misses},
                            {"identity_switches", o.identity_switches}});
    nlohmann::json ow = nlohmann::json::object();
    for (const ObjectWindowScores& d : objects->windows)
      ow[window_key(d.window_us)] = {{"window_us", d.window_us},
                                     {"object_windows", d.object_windows},
                                     {"detected_windows", d.detected_windows},
                                     {"success_rate", d.success_rate},
                                     {"mean_iou", d.mean_iou}};
    j["objects"] = {{"truth", objects->truth_file},
                    {"tracks", objects->tracks_file},
                    {"event_objects", event_objects_file.empty() ? nlohmann::json() : nlohmann::json(event_objects_file)},
                    {"period_us", m.period_us},
                    {"duration_s", seconds},
                    {"objects", m.objects.size()},
                    {"present_periods", m.present_periods},
                    {"matched_periods", m.matched_periods},
                    {"success_rate", m.success_rate},
                    {"misses", m.misses},
                    {"misses_per_10s", per_10s(m.misses, seconds)},
                    {"confirmed_tracks", m.confirmed_tracks},
                    {"false_tracks", m.false_tracks.size()},
                    {"false_track_ids", m.false_tracks},
                    {"false_tracks_per_10s", per_10s(m.false_tracks.size(), seconds)},
                    {"identity_switches", m.identity_switches},
                    {"identity_switches_per_10s", per_10s(m.identity_switches, seconds)},
                    {"per_object", per_object},
                    {"windows", ow}};
  }
  return j;
}

}  // namespace imd
