#include "keywords.hpp"

#include <stdexcept>

#include "parallel/worker_pool.hpp"

namespace imd::python {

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
