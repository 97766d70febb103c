// imd eval LABELLED --truth REC --out DIR: how well the independent-motion labels match the
// recording's ground truth (its per-event labels or, as the paper did, its object ROI):
// precision and recall as T sweeps (Fig. 5), box IoU and detection rate per 10 ms window, the
// mean distance over time (Fig. 4) and the x of events labelled independent over time (Fig. 7).
// Beside them, the labels of every event (event_labels.imdarr beside LABELLED or --event-labels,
// else LABELLED's flow labels alone) scored per event and per 10 and 30 ms window, and the run's
// tracks (objects.csv) against the true objects (eval/dense_label_evaluation.hpp).

#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/option_values.hpp"
#include "cli/read_options.hpp"
#include "eval/dense_label_evaluation.hpp"
#include "eval/gnuplot_figure.hpp"
#include "eval/label_evaluation.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/output_folder.hpp"

namespace imd::cli {

namespace {

struct EvalArgs {
  std::string labelled, truth, out, name, window = "10ms", bin = "50ms";
  std::string event_labels, event_objects, objects;
  bool roi = false, json = false;
};

// The dense labels, track ids and tracks to score: as given, else those beside LABELLED (or
// beside --event-labels) that exist.
DenseEvaluationInputs eval_dense_inputs(const EvalArgs& a) {
  namespace fs = std::filesystem;
  const fs::path folder = fs::path(a.labelled.empty() ? a.event_labels : a.labelled).parent_path();
  const auto beside = [&](const std::string& given, const char* name) {
    if (!given.empty()) return given;
    const fs::path p = folder / name;
    return fs::exists(p) ? p.string() : std::string();
  };
  DenseEvaluationInputs in;
  in.recording = a.truth;
  in.roi = a.roi;
  in.event_labels = beside(a.event_labels, "event_labels.imdarr");
  in.labelled = a.labelled;
  in.event_objects = beside(a.event_objects, "event_objects.imdarr");
  in.tracks = beside(a.objects, "objects.csv");
  return in;
}

void print_dense_scores(const DenseEvaluation& d) {
  const EventScores& s = d.scores;
  std::printf("  all %llu events (%s): precision %.3f, recall %.3f, F1 %.3f, IoU %.3f\n", static_cast<unsigned long long>(s.events),
              d.source == "event_labels" ? std::filesystem::path(d.labels_file).filename().c_str() : "corner labels only", s.precision(),
              s.recall(), s.f1(), s.iou());
  for (const DenseWindowScores& w : d.windows)
    std::printf("  %lld ms windows of all events: success %.3f (of %llu with the object), false alarms %.3f (%llu of %llu without)\n",
                static_cast<long long>(w.window_us / 1000), w.success_rate, static_cast<unsigned long long>(w.summary.object_windows),
                w.false_alarm_rate, static_cast<unsigned long long>(w.summary.false_alarm_windows),
                static_cast<unsigned long long>(w.background_windows));
  if (!d.objects) return;
  const ObjectMatching& m = d.objects->matching;
  const double per10 = d.duration_s() > 0 ? 10.0 / d.duration_s() : 0;
  std::printf("  objects (%zu): success %.3f of %llu periods, %llu misses; %zu false tracks (%.2f per 10 s) of %llu confirmed; "
              "%llu identity switches (%.2f per 10 s)\n",
              m.objects.size(), m.success_rate, static_cast<unsigned long long>(m.present_periods), static_cast<unsigned long long>(m.misses),
              m.false_tracks.size(), static_cast<double>(m.false_tracks.size()) * per10, static_cast<unsigned long long>(m.confirmed_tracks),
              static_cast<unsigned long long>(m.identity_switches), static_cast<double>(m.identity_switches) * per10);
  for (const ObjectWindowScores& w : d.objects->windows)
    std::printf("  %lld ms windows per object: success %.3f (of %llu), mean box IoU %.3f\n", static_cast<long long>(w.window_us / 1000),
                w.success_rate, static_cast<unsigned long long>(w.object_windows), w.mean_iou);
}

void write_dense_score_files(const DenseEvaluation& d, const std::string& dir) {
  std::string csv = "window_us,t_start_us,object_events,independent_events,object_x_min,object_y_min,object_x_max,object_y_max,"
                    "detection_x_min,detection_y_min,detection_x_max,detection_y_max,iou\n";
  for (const DenseWindowScores& w : d.windows)
    for (const DetectionWindow& x : w.windows) {
      char line[288];
      std::snprintf(line, sizeof line, "%lld,%lld,%llu,%llu,%d,%d,%d,%d,%d,%d,%d,%d,%.4f\n", static_cast<long long>(w.window_us),
                    static_cast<long long>(x.t_start), static_cast<unsigned long long>(x.object_events),
                    static_cast<unsigned long long>(x.independent_events), x.object.x_min, x.object.y_min, x.object.x_max, x.object.y_max,
                    x.detection.x_min, x.detection.y_min, x.detection.x_max, x.detection.y_max, intersection_over_union(x.object, x.detection));
      csv += line;
    }
  write_file_atomically(dir + "event_windows.csv", csv);
  if (!d.objects) return;
  csv = "t_start_us,object,track,iou,identity_switch\n";
  for (const ObjectPeriodMatch& p : d.objects->matching.periods) {
    char line[96];
    std::snprintf(line, sizeof line, "%lld,%u,%u,%.4f,%d\n", static_cast<long long>(p.t), p.object, p.track, p.iou, p.identity_switch ? 1 : 0);
    csv += line;
  }
  write_file_atomically(dir + "object_periods.csv", csv);
}

std::string plot_header(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  return "set terminal pngcairo size 800,600 font 'sans,11'\nset output out\nset datafile separator ','\nset grid\n"
         "set title '" + title + "'\nset xlabel '" + xlabel + "'\nset ylabel '" + ylabel + "'\n";
}

// The corner-level files and figures of LABELLED; returns their summary (eval.json's keys).
nlohmann::json write_flow_label_files(const LabelEvaluation& result, const std::string& name, const std::string& dir, std::int64_t bin_us) {
  const PrCurve& c = result.curve;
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
  for (const DetectionWindow& d : result.windows) {
    char line[256];
    std::snprintf(line, sizeof line, "%lld,%llu,%llu,%d,%d,%d,%d,%d,%d,%d,%d,%.4f\n", static_cast<long long>(d.t_start),
                  static_cast<unsigned long long>(d.object_events), static_cast<unsigned long long>(d.independent_events), d.object.x_min,
                  d.object.y_min, d.object.x_max, d.object.y_max, d.detection.x_min, d.detection.y_min, d.detection.x_max,
                  d.detection.y_max, intersection_over_union(d.object, d.detection));
    csv += line;
  }
  write_file_atomically(dir + "detection_windows.csv", csv);

  csv = "t_s,background_mean_distance,background_events,object_mean_distance,object_events\n";
  for (const DistanceBin& b : result.bins) {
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
  const std::string time_range = result.bins.empty() ? std::string() :
      "set xrange [" + std::to_string(static_cast<double>(result.bins.front().t_start) * 1e-6) + ":" +
      std::to_string(static_cast<double>(result.bins.back().t_start + bin_us) * 1e-6) + "]\n";
  csv = "t_s,x,object\n";
  for (const IndependentPoint& p : result.independent) {
    char line[64];
    std::snprintf(line, sizeof line, "%.6f,%d,%d\n", static_cast<double>(p.t) * 1e-6, p.x, p.object ? 1 : 0);
    csv += line;
  }
  write_file_atomically(dir + "independent_x_over_time.csv", csv);
  render_gnuplot_png(plot_header("x of the events labelled independent motion: " + name, "time (s)", "x (px)") +
                         "set key top right\nset yrange [0:" + std::to_string(result.geometry.width) + "]\n" + time_range +
                         "plot '" + dir + "independent_x_over_time.csv' every ::1 using 1:($3 == 1 ? $2 : NaN) with points pt 7 ps 0.3 "
                         "lc rgb '#d02020' title 'object (true positives)', '' every ::1 using 1:($3 == 0 ? $2 : NaN) with points pt 7 "
                         "ps 0.3 lc rgb '#3060c0' title 'background (false positives)'\n",
                     dir + "independent_x_over_time.png");

  return result.summary();
}

void run_eval(const EvalArgs& a) {
  OutputFolder folder(a.out, "eval.json");
  if (a.labelled.empty() && a.event_labels.empty())
    throw CLI::ValidationError("eval", "give LABELLED (labelled.imdlab), --event-labels FILE, or both");
  LabelEvaluationOptions options;
  options.window_us = parse_duration_us(a.window);
  options.bin_us = parse_duration_us(a.bin);
  options.roi = a.roi;
  options.validate();
  const std::int64_t bin_us = options.bin_us;
  // Everything is scored before anything is written, so that a bad input leaves no output.
  std::optional<LabelEvaluation> scored;
  if (!a.labelled.empty()) {
    EventArrayReader<LabelledEvent> labelled(a.labelled);
    LabelEvaluator evaluator(a.truth, options);
    std::vector<LabelledEvent> block(1 << 16);
    while (const std::size_t n = labelled.read(block)) evaluator.add(std::span(block).first(n), a.labelled);
    scored = evaluator.finish();
  }
  const DenseEvaluation dense = evaluate_dense_labels(eval_dense_inputs(a));
  const std::string name = a.name.empty() ? std::filesystem::path(a.truth).filename().string() : a.name;
  const std::string dir = folder.path() + "/";
  write_dense_score_files(dense, dir);
  nlohmann::json summary;
  if (scored) {
    summary = write_flow_label_files(*scored, name, dir, bin_us);
  } else {
    summary = {{"ground_truth", a.roi ? "roi" : "labels"}};
  }
  summary["labelled"] = a.labelled.empty() ? nlohmann::json() : nlohmann::json(a.labelled);
  summary["truth"] = a.truth;
  summary["name"] = name;
  summary.update(dense.summary());
  write_file_atomically(dir + "eval.json", summary.dump(2) + "\n");
  folder.commit();
  if (a.json) {
    std::printf("%s\n", summary.dump(2).c_str());
    return;
  }
  if (scored) {
    const PrCurve& c = scored->curve;
    const WindowDetectionSummary& w = scored->window_summary;
    std::printf("%s: %llu flow events, %llu independent; average precision %.3f; precision at recall 20 %% %.3f, 40 %% %.3f, 60 %% %.3f\n",
                name.c_str(), static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.positives), c.average_precision,
                c.precision_at_recall(0.2), c.precision_at_recall(0.4), c.precision_at_recall(0.6));
    std::printf("  %s windows: mean box IoU %.3f, detection rate %.3f (of %llu with the object), %llu false alarms\n", a.window.c_str(),
                w.mean_iou, w.detection_rate, static_cast<unsigned long long>(w.object_windows),
                static_cast<unsigned long long>(w.false_alarm_windows));
  } else {
    std::printf("%s:\n", name.c_str());
  }
  print_dense_scores(dense);
  std::printf("wrote %s: eval.json, %sevent_windows.csv%s\n", a.out.c_str(),
              scored ? "precision_recall, distance_over_time, independent_x_over_time (.csv, .png), detection_windows.csv, " : "",
              dense.objects ? ", object_periods.csv" : "");
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "score independent-motion labels against a recording's ground truth, with figures");
  sub->add_option("LABELLED", args->labelled,
                  "labelled flow events from imd run (labelled.imdlab); event_labels.imdarr, event_objects.imdarr and objects.csv beside it are scored too")
      ->check(CLI::ExistingFile);
  sub->add_option("--truth", args->truth, "the recording they come from (labels.imdarr, or roi.txt with --roi)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "folder for eval.json and the figures with their data")->required();
  sub->add_option("--name", args->name, "the recording's name in the figures (default: its folder name)");
  // At least 1 ms each: a window or bin per microsecond of an hour's recording would be billions.
  add_duration_option(*sub, "--window", args->window, "window of the IoU and detection rate (10ms)", 1000, 3600LL * 1000000);
  add_duration_option(*sub, "--bin", args->bin, "bin of the distance over time (50ms)", 1000, 3600LL * 1000000);
  sub->add_option("--event-labels", args->event_labels,
                  "labels of every event (event_labels.imdarr: 0/1 per input event), scored over all events; without LABELLED, the only labels")
      ->check(CLI::ExistingFile);
  sub->add_option("--event-objects", args->event_objects, "track id of every event (event_objects.imdarr), for the per-object windows")
      ->check(CLI::ExistingFile);
  sub->add_option("--objects", args->objects, "the run's tracks (objects.csv), matched to the recording's objects.txt (or roi.txt)")
      ->check(CLI::ExistingFile);
  sub->add_flag("--roi", args->roi, "positives are events inside the object's box (roi.txt), as the paper's hand labels");
  sub->add_flag("--json", args->json, "print the summary as JSON");
  sub->callback([args] { run_eval(*args); });
}

}  // namespace imd::cli
