// imd eval LABELLED --truth REC --out DIR: how well the independent-motion labels match the
// recording's ground truth (its per-event labels or, as the paper did, its object ROI):
// precision and recall as T sweeps (Fig. 5), box IoU and detection rate per 10 ms window, the
// mean distance over time (Fig. 4) and the x of events labelled independent over time (Fig. 7).

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/read_options.hpp"
#include "eval/gnuplot_figure.hpp"
#include "eval/label_evaluation.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"

namespace imd::cli {

namespace {

struct EvalArgs {
  std::string labelled, truth, out, name, window = "10ms", bin = "50ms";
  bool roi = false, json = false;
};

std::string plot_header(const std::string& title, const std::string& xlabel, const std::string& ylabel) {
  return "set terminal pngcairo size 800,600 font 'sans,11'\nset output out\nset datafile separator ','\nset grid\n"
         "set title '" + title + "'\nset xlabel '" + xlabel + "'\nset ylabel '" + ylabel + "'\n";
}

void run_eval(const EvalArgs& a) {
  LabelEvaluationOptions options;
  options.window_us = parse_duration_us(a.window);
  options.bin_us = parse_duration_us(a.bin);
  options.roi = a.roi;
  const std::int64_t bin_us = options.bin_us;
  EventArrayReader<LabelledEvent> labelled(a.labelled);
  LabelEvaluator evaluator(a.truth, options);
  std::vector<LabelledEvent> block(1 << 16);
  while (const std::size_t n = labelled.read(block)) evaluator.add(std::span(block).first(n), a.labelled);
  const LabelEvaluation result = evaluator.finish();
  const PrCurve& c = result.curve;
  const WindowDetectionSummary& w = result.window_summary;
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

  nlohmann::json summary = result.summary();
  summary["labelled"] = a.labelled;
  summary["truth"] = a.truth;
  summary["name"] = name;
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
