// imd eval LABELLED --truth REC --out DIR: how well the independent-motion labels match the
// recording's ground truth (its per-event labels or, as the paper did, its object ROI):
// precision and recall as T sweeps (Fig. 5), box IoU and detection rate per 10 ms window, the
// mean distance over time (Fig. 4) and the x of events labelled independent over time (Fig. 7).

#include <cstdio>
#include <filesystem>
#include <limits>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/read_options.hpp"
#include "eval/distance_timeline.hpp"
#include "eval/even_sample.hpp"
#include "eval/gnuplot_figure.hpp"
#include "eval/precision_recall.hpp"
#include "eval/window_detection.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/recording.hpp"

namespace imd::cli {

namespace {

struct EvalArgs {
  std::string labelled, truth, out, name, window = "10ms", bin = "50ms";
  bool roi = false, json = false;
};

// Walks the recording's events alongside the labelled events (a subsequence of them, in
// order), saying of each whether it truly belongs to the moving object.
class RecordingTruth {
 public:
  RecordingTruth(const std::string& dir, bool roi) : paths_{dir}, events_(open_event_reader(paths_.events())), use_roi_(roi) {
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
  bool object(const Event& e, const std::string& labelled_path, std::uint64_t index, OnEvent on_event) {
    while (true) {
      if (!next_event()) {
        throw std::runtime_error(labelled_path + ": labelled event " + std::to_string(index) + " (t " + std::to_string(e.t) +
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

struct IndependentPoint {
  std::int64_t t;
  int x;
  bool object;
};

std::string plot_header(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  return "set terminal pngcairo size 800,600 font 'sans,11'\nset output out\nset datafile separator ','\nset grid\n"
         "set title '" + title + "'\nset xlabel '" + xlabel + "'\nset ylabel '" + ylabel + "'\n";
}

// The best precision at recall 0, 0.05, ..., 1 (a curve on a common grid, so that curves of
// several runs can be averaged).
nlohmann::json interpolated_precision(const PrCurve& c) {
  nlohmann::json grid = nlohmann::json::array();
  for (int i = 0; i <= 20; ++i) grid.push_back({{"recall", i / 20.0}, {"precision", c.precision_at_recall(i / 20.0)}});
  return grid;
}

void run_eval(const EvalArgs& a) {
  const std::int64_t window_us = parse_duration_us(a.window), bin_us = parse_duration_us(a.bin);
  EventArrayReader<LabelledEvent> labelled(a.labelled);
  RecordingTruth truth(a.truth, a.roi);
  PrecisionRecall pr;
  WindowDetection windows(window_us);
  DistanceTimeline timeline(bin_us);
  EvenSample<IndependentPoint> independent_points(20000);
  const auto on_event = [&](const Event& e, bool object) { windows.add_event(e.t, e.x, e.y, object); };
  std::vector<LabelledEvent> block(1 << 16);
  std::uint64_t index = 0;
  while (const std::size_t n = labelled.read(block))
    for (std::size_t i = 0; i < n; ++i) {
      const LabelledEvent& l = block[i];
      const Event& e = l.flow.event;
      const bool object = truth.object(e, a.labelled, index++, on_event);
      pr.add(l.distance, object);
      timeline.add(e.t, l.distance, object);
      if (l.independent) {
        windows.add_independent(e.t, e.x, e.y);
        independent_points.add({e.t, e.x, object});
      }
    }
  truth.rest(on_event);
  const PrCurve c = pr.curve();
  const WindowDetectionSummary w = windows.summary();
  std::filesystem::create_directories(a.out);
  const std::string name = a.name.empty() ? std::filesystem::path(a.truth).filename().string() : a.name;
  const std::string dir = a.out + "/";

  std::string csv = "threshold,precision,recall,labelled,true_positives\n";
  for (const PrPoint& p : c.points) {
    char line[160];
    std::snprintf(line, sizeof line, "%.6g,%.6f,%.6f,%llu,%llu\n", p.threshold, p.precision, p.recall,
                  static_cast<unsigned long long>(p.labelled), static_cast<unsigned long long>(p.true_positives));
    csv += line;
  }
  write_file_atomically(dir + "precision_recall.csv", csv);
  render_gnuplot_png(plot_header("independent motion: precision against recall as T sweeps", "recall", "precision") +
                         "set xrange [0:1]\nset yrange [0:1.02]\nset key bottom left\n"
                         "plot '" + dir + "precision_recall.csv' every ::1 using 3:2 with lines lw 2 title '" + name + "'\n",
                     dir + "precision_recall.png");

  csv = "t_start_us,object_events,independent_events,object_x_min,object_y_min,object_x_max,object_y_max,"
        "detection_x_min,detection_y_min,detection_x_max,detection_y_max,iou\n";
  for (const DetectionWindow& d : windows.windows()) {
    char line[256];
    std::snprintf(line, sizeof line, "%lld,%llu,%llu,%d,%d,%d,%d,%d,%d,%d,%d,%.4f\n", static_cast<long long>(d.t_start),
                  static_cast<unsigned long long>(d.object_events), static_cast<unsigned long long>(d.independent_events), d.object.x_min,
                  d.object.y_min, d.object.x_max, d.object.y_max, d.detection.x_min, d.detection.y_min, d.detection.x_max,
                  d.detection.y_max, intersection_over_union(d.object, d.detection));
    csv += line;
  }
  write_file_atomically(dir + "detection_windows.csv", csv);

  csv = "t_s,background_mean_distance,background_events,object_mean_distance,object_events\n";
  for (const DistanceBin& b : timeline.bins()) {
    char line[160];
    std::snprintf(line, sizeof line, "%.4f,%.4f,%llu,%.4f,%llu\n", static_cast<double>(b.t_start + bin_us / 2) * 1e-6,
                  b.background_mean(), static_cast<unsigned long long>(b.background), b.object_mean(),
                  static_cast<unsigned long long>(b.object));
    csv += line;
  }
  write_file_atomically(dir + "distance_over_time.csv", csv);
  render_gnuplot_png(plot_header("mean Mahalanobis distance over time: " + name, "time (s)", "mean distance") +
                         "set datafile missing 'nan'\nset key top left\n"
                         "plot '" + dir + "distance_over_time.csv' every ::1 using 1:($3 > 0 ? $2 : NaN) with lines lw 2 lc rgb '#3060c0' "
                         "title 'background', '' every ::1 using 1:($5 > 0 ? $4 : NaN) with lines lw 2 lc rgb '#d02020' title 'object'\n",
                     dir + "distance_over_time.png");

  // Fixed axes, so that a figure with no point (nothing labelled) still draws.
  const std::string time_range = timeline.bins().empty() ? std::string() :
      "set xrange [" + std::to_string(static_cast<double>(timeline.bins().front().t_start) * 1e-6) + ":" +
      std::to_string(static_cast<double>(timeline.bins().back().t_start + bin_us) * 1e-6) + "]\n";
  csv = "t_s,x,object\n";
  for (const IndependentPoint& p : independent_points.items()) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f,%d,%d\n", static_cast<double>(p.t) * 1e-6, p.x, p.object ? 1 : 0);
    csv += line;
  }
  write_file_atomically(dir + "independent_x_over_time.csv", csv);
  render_gnuplot_png(plot_header("x of the events labelled independent motion: " + name, "time (s)", "x (px)") +
                         "set key top right\nset yrange [0:" + std::to_string(truth.geometry().width) + "]\n" + time_range +
                         "plot '" + dir + "independent_x_over_time.csv' every ::1 using 1:($3 == 1 ? $2 : NaN) with points pt 7 ps 0.3 "
                         "lc rgb '#d02020' title 'object (true positives)', '' every ::1 using 1:($3 == 0 ? $2 : NaN) with points pt 7 "
                         "ps 0.3 lc rgb '#3060c0' title 'background (false positives)'\n",
                     dir + "independent_x_over_time.png");

  const nlohmann::json summary = {
      {"labelled", a.labelled},
      {"truth", a.truth},
      {"ground_truth", a.roi ? "roi" : "labels"},
      {"name", name},
      {"flow_events", c.events},
      {"positives", c.positives},
      {"average_precision", c.average_precision},
      {"precision_at_recall", {{"0.2", c.precision_at_recall(0.2)}, {"0.4", c.precision_at_recall(0.4)}, {"0.6", c.precision_at_recall(0.6)}}},
      {"interpolated_precision", interpolated_precision(c)},
      {"windows",
       {{"window_us", window_us},
        {"windows", w.windows},
        {"object_windows", w.object_windows},
        {"mean_iou", w.mean_iou},
        {"detection_rate", w.detection_rate},
        {"false_alarm_windows", w.false_alarm_windows}}}};
  write_file_atomically(dir + "eval.json", summary.dump(2) + "\n");
  if (a.json) {
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("%s: %llu flow events, %llu independent; average precision %.3f; precision at recall 20 %% %.3f, 40 %% %.3f, 60 %% %.3f\n",
                name.c_str(), static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.positives), c.average_precision,
                c.precision_at_recall(0.2), c.precision_at_recall(0.4), c.precision_at_recall(0.6));
    std::printf("  %s windows: mean box IoU %.3f, detection rate %.3f (of %llu with the object), %llu false alarms\n", a.window.c_str(),
                w.mean_iou, w.detection_rate, static_cast<unsigned long long>(w.object_windows),
                static_cast<unsigned long long>(w.false_alarm_windows));
    std::printf("wrote %s: eval.json, precision_recall, distance_over_time, independent_x_over_time (.csv, .png), detection_windows.csv\n",
                a.out.c_str());
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "score independent-motion labels against a recording's ground truth, with figures");
  sub->add_option("LABELLED", args->labelled, "labelled flow events from imd run (labelled.imdlab)")->required()->check(CLI::ExistingFile);
  sub->add_option("--truth", args->truth, "the recording they come from (labels.imdarr, or roi.txt with --roi)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "folder for eval.json and the figures with their data")->required();
  sub->add_option("--name", args->name, "the recording's name in the figures (default: its folder name)");
  sub->add_option("--window", args->window, "window of the IoU and detection rate (10ms)");
  sub->add_option("--bin", args->bin, "bin of the distance over time (50ms)");
  sub->add_flag("--roi", args->roi, "positives are events inside the object's box (roi.txt), as the paper's hand labels");
  sub->add_flag("--json", args->json, "print the summary as JSON");
  sub->callback([args] { run_eval(*args); });
}

}  // namespace imd::cli
