#include "keywords.hpp"

#include <algorithm>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "cli/classifier_options.hpp"
#include "cli/harris_options.hpp"
#include "cli/object_options.hpp"
#include "cli/option_values.hpp"
#include "cli/read_options.hpp"
#include "cli/threads_option.hpp"
#include "cli/tracker_options.hpp"
#include "cli/training_options.hpp"
#include "cli/velocity_options.hpp"
#include "parallel/worker_pool.hpp"

namespace imd::python {

namespace {

// The options the keywords share with the command line, defined by the same helpers; only
// their checks are used.
CLI::App& command_line_options() {
  struct Targets {
    cli::HarrisArgs harris;
    cli::TrackerArgs tracker;
    cli::ClassifierArgs classifier;
    cli::ObjectArgs objects;
    cli::ReadArgs read;
    std::string velocity;
    AdaptiveWindowParameters estimator;
    TrainingOptions training;
    TrainingRunOptions run;
    unsigned threads = 1;
  };
  static Targets targets;
  static CLI::App app;
  static const bool defined = [] {
    cli::add_harris_options(app, targets.harris);
    cli::add_tracker_options(app, targets.tracker);
    cli::add_classifier_options(app, targets.classifier);
    cli::add_object_options(app, targets.objects);
    cli::add_read_options(app, targets.read);
    cli::add_velocity_options(app, targets.velocity, targets.estimator);
    cli::add_training_options(app, targets.training, targets.run);
    cli::add_threads_option(app, targets.threads);
    cli::check_option_values(app);
    return true;
  }();
  static_cast<void>(defined);
  return app;
}

}  // namespace

void check_keyword(const char* name, const py::handle& value) {
  std::string flag = std::string("--") + name;
  std::replace(flag.begin(), flag.end(), '_', '-');
  CLI::Option* option = command_line_options().get_option_no_throw(flag);
  if (!option || option->get_items_expected_max() == 0) return;  // no such option, or a flag
  std::vector<py::handle> items;
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    for (const py::handle item : value) items.push_back(item);
  } else {
    items.push_back(value);
  }
  for (const py::handle item : items) {
    const std::string text = py::str(item).cast<std::string>();
    if (const std::string refusal = cli::option_value_refusal(*option, text); !refusal.empty())
      throw py::value_error(std::string(name) + "=" + py::repr(value).cast<std::string>() + ": " + refusal);
  }
}

void Keywords::finish(const std::string& where) const {
  for (const auto& item : left_)
    throw py::type_error(where + ": unexpected keyword argument '" + item.first.cast<std::string>() +
                         "' (keywords are the command line's options without dashes, e.g. corner_threshold=)");
}

bool is_paper_preset(const std::string& preset) {
  if (preset != "imd" && preset != "paper") throw std::invalid_argument("preset \"" + preset + "\": expected \"imd\" or \"paper\"");
  return preset == "paper";
}

HarrisParameters harris_from(Keywords& k, bool paper) {
  HarrisParameters p = paper ? HarrisParameters::paper() : HarrisParameters{};
  k.take("radius", p.radius);
  k.take("window_events", p.window_events);
  k.take("sobel", p.sobel_size);
  k.take("sigma", p.sigma);
  k.take("k", p.k);
  k.take("corner_threshold", p.threshold);
  k.take("split_polarity", p.split_polarity);
  p.validate();
  return p;
}

TrackerParameters tracker_from(Keywords& k, bool paper) {
  TrackerParameters p = paper ? TrackerParameters::paper() : TrackerParameters{};
  k.take("distance", p.max_distance_px);
  k.take("fifo", p.fifo_events);
  k.take("refresh", p.refresh_s);
  k.take("informative", p.informative_events);
  k.take("centroid", p.to_centroid);
  k.take("join_window", p.join_window_s);
  k.take("max_span", p.max_span_s);
  k.take("border", p.border_px);
  k.take("time_scale", p.time_scale_px_per_s);
  k.take("predict_position", p.predict_position);
  k.take("fit_span", p.fit_span_s);
  k.take("fit_min", p.fit_min_events);
  k.take("fit_travel", p.fit_travel_px);
  k.take("fit_span_max", p.fit_span_max_s);
  k.take("fit_agreement", p.fit_agreement);
  k.take("span_events", p.span_events);
  k.take("outlier", p.outlier_px);
  k.take("break_events", p.break_events);
  k.take("drift", p.drift_px);
  k.take("drift_weight", p.drift_weight);
  p.validate();
  return p;
}

ClassifierOptions classifier_from(Keywords& k, bool paper) {
  ClassifierOptions o = paper ? ClassifierOptions::paper() : ClassifierOptions{};
  k.take("threshold", o.threshold);
  k.take("time_aligned", o.time_aligned);
  k.take("fit_covariance", o.fit_covariance);
  k.take("prediction_step", o.step_s);
  o.validate();
  return o;
}

ModelTrainingOptions training_from(Keywords& k, bool paper, const std::string& kind) {
  ModelTrainingOptions o;
  o.run.harris = harris_from(k, paper);
  o.run.tracker = tracker_from(k, paper);
  if (paper) o.run = TrainingRunOptions::paper(o.run.harris, o.run.tracker);
  o.run.corner_threads = all_cores();
  k.take("min_clusters", o.run.min_clusters);
  k.take("recent", o.run.recent_s);
  k.take("time_aligned", o.run.time_aligned);
  k.take("threads", o.run.corner_threads);
  o.kind = !kind.empty() ? kind : paper ? "svr" : "flow-field";
  std::string velocity = "auto";
  k.take("velocity", velocity);
  o.velocity = parse_velocity_source(velocity);
  k.take("window", o.estimator.max_window);
  k.take("noise_bound", o.estimator.noise_bound);
  k.take("velocity_fit", o.estimator.order);
  k.take("time_offset_us", o.time_offset_us);
  k.take("cv", o.svr.folds);
  k.take("c_grid", o.svr.c_grid);
  k.take("gamma_grid", o.svr.gamma_grid);
  k.take("nu_grid", o.svr.nu_grid);
  k.take("max_samples", o.svr.max_samples);
  o.validate();
  return o;
}

}  // namespace imd::python
