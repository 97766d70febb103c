// imd eval LABELLED --truth REC --out DIR: precision and recall of the independent-motion labels
// as T sweeps, against the recording's per-event labels or, as the paper did, its object ROI.

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "eval/gnuplot_figure.hpp"
#include "eval/precision_recall.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"

namespace imd::cli {

namespace {

struct EvalArgs {
  std::string labelled, truth, out, name;
  bool roi = false, json = false;
};

// Whether each labelled event is truly independent motion, from the recording it came from.
class Truth {
 public:
  Truth(const std::string& dir, bool roi) : paths_{dir}, events_(paths_.events()), use_roi_(roi) {
    if (roi) {
      rois_ = read_roi_log(paths_.roi());
    } else {
      if (!std::filesystem::exists(paths_.labels()))
        throw std::runtime_error(paths_.labels() + ": missing (per-event labels; --roi uses roi.txt instead)");
      labels_ = std::make_unique<EventArrayReader<EventLabel>>(paths_.labels());
    }
  }
  // Labelled events come in the recording's order (a subsequence of its events).
  bool independent(const Event& e, const std::string& labelled_path, std::uint64_t index) {
    while (true) {
      if (next_ == count_) {
        count_ = events_.read(block_);
        if (labels_ && labels_->read(std::span(block_labels_).first(count_)) != count_)
          throw std::runtime_error(paths_.labels() + ": ends before the events");
        next_ = 0;
        if (count_ == 0)
          throw std::runtime_error(labelled_path + ": labelled event " + std::to_string(index) + " (t " + std::to_string(e.t) +
                                   " µs) is not in " + paths_.events() + ": not labelled from this recording");
      }
      const std::size_t i = next_++;
      if (!(block_[i] == e)) continue;
      if (!use_roi_) return block_labels_[i] == EventLabel::object;
      while (roi_next_ < rois_.size() && rois_[roi_next_].t <= e.t) ++roi_next_;
      return roi_next_ > 0 && rois_[roi_next_ - 1].contains(e.x, e.y);
    }
  }

 private:
  RecordingPaths paths_;
  NativeReader events_;
  bool use_roi_;
  std::vector<RegionOfInterest> rois_;
  std::size_t roi_next_ = 0;
  std::unique_ptr<EventArrayReader<EventLabel>> labels_;
  EventBuffer block_ = EventBuffer(1 << 16);
  std::vector<EventLabel> block_labels_ = std::vector<EventLabel>(1 << 16);
  std::size_t next_ = 0, count_ = 0;
};

void run_eval(const EvalArgs& a) {
  EventArrayReader<LabelledEvent> labelled(a.labelled);
  Truth truth(a.truth, a.roi);
  PrecisionRecall pr;
  std::vector<LabelledEvent> block(1 << 16);
  std::uint64_t index = 0;
  while (const std::size_t n = labelled.read(block))
    for (std::size_t i = 0; i < n; ++i) pr.add(block[i].distance, truth.independent(block[i].flow.event, a.labelled, index++));
  const PrCurve c = pr.curve();
  std::filesystem::create_directories(a.out);
  const std::string name = a.name.empty() ? std::filesystem::path(a.truth).filename().string() : a.name;
  nlohmann::json curve = nlohmann::json::array();
  std::string csv = "threshold,precision,recall,labelled,true_positives\n";
  for (const PrPoint& p : c.points) {
    curve.push_back({{"threshold", p.threshold}, {"precision", p.precision}, {"recall", p.recall}, {"labelled", p.labelled}});
    char line[160];
    std::snprintf(line, sizeof line, "%.6g,%.6f,%.6f,%llu,%llu\n", p.threshold, p.precision, p.recall,
                  static_cast<unsigned long long>(p.labelled), static_cast<unsigned long long>(p.true_positives));
    csv += line;
  }
  const nlohmann::json summary = {{"labelled", a.labelled},
                                  {"truth", a.truth},
                                  {"ground_truth", a.roi ? "roi" : "labels"},
                                  {"name", name},
                                  {"flow_events", c.events},
                                  {"positives", c.positives},
                                  {"average_precision", c.average_precision},
                                  {"precision_at_recall", {{"0.2", c.precision_at_recall(0.2)}, {"0.4", c.precision_at_recall(0.4)},
                                                           {"0.6", c.precision_at_recall(0.6)}}}};
  nlohmann::json full = summary;
  full["curve"] = curve;
  AtomicOutput json_out(a.out + "/precision_recall.json");
  json_out.write(full.dump(2) + "\n");
  json_out.commit();
  AtomicOutput csv_out(a.out + "/precision_recall.csv");
  csv_out.write(csv);
  csv_out.commit();
  const std::string script =
      "set terminal pngcairo size 800,600 font 'sans,11'\nset output out\n"
      "set datafile separator ','\nset xlabel 'recall'\nset ylabel 'precision'\nset xrange [0:1]\nset yrange [0:1.02]\n"
      "set grid\nset key bottom left\nset title 'independent motion: precision against recall as T sweeps'\n"
      "plot '" + a.out + "/precision_recall.csv' every ::1 using 3:2 with lines lw 2 title '" + name + "'\n";
  render_gnuplot_png(script, a.out + "/precision_recall.png");
  if (a.json) {
    std::printf("%s\n", summary.dump(2).c_str());
  } else {
    std::printf("%s: %llu flow events, %llu independent; average precision %.3f; precision at recall 20 %% %.3f, 40 %% %.3f, 60 %% %.3f\n",
                name.c_str(), static_cast<unsigned long long>(c.events), static_cast<unsigned long long>(c.positives), c.average_precision,
                c.precision_at_recall(0.2), c.precision_at_recall(0.4), c.precision_at_recall(0.6));
    std::printf("wrote %s/precision_recall.{json,csv,png}\n", a.out.c_str());
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* sub = app.add_subcommand("eval", "precision and recall of independent-motion labels as T sweeps");
  sub->add_option("LABELLED", args->labelled, "labelled flow events from imd detect (.imdlab)")->required()->check(CLI::ExistingFile);
  sub->add_option("--truth", args->truth, "the recording they come from (labels.imdarr, or roi.txt with --roi)")
      ->required()
      ->check(CLI::ExistingDirectory);
  sub->add_option("--out", args->out, "folder for precision_recall.json, .csv and .png")->required();
  sub->add_option("--name", args->name, "the curve's name in the figure (default: the recording's folder name)");
  sub->add_flag("--roi", args->roi, "positives are events inside the object's box (roi.txt), as the paper's hand labels");
  sub->add_flag("--json", args->json, "print the summary as JSON");
  sub->callback([args] { run_eval(*args); });
}

}  // namespace imd::cli
