// imd train REC... --out MODEL: the ego-motion model from recordings of a static scene.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/bag_topic_options.hpp"
#include "cli/commands.hpp"
#include "cli/given_option.hpp"
#include "cli/harris_options.hpp"
#include "cli/progress.hpp"
#include "cli/threads_option.hpp"
#include "cli/time_offset_option.hpp"
#include "cli/tracker_options.hpp"
#include "cli/training_options.hpp"
#include "cli/velocity_options.hpp"
#include "pipeline/model_training.hpp"

namespace imd::cli {

namespace {

struct TrainArgs {
  std::vector<std::string> recordings;
  std::string out, velocity = "auto", time_offset;
  HarrisArgs harris;
  TrackerArgs tracker;
  AdaptiveWindowParameters estimator;
  BagTopics topics;
  TrainingOptions training;
  FlowFieldOptions field;
  TrainingRunOptions run;
  std::string model = "flow-field";
  bool json = false, quiet = false;
  const CLI::App* app = nullptr;
};

void run_train(const TrainArgs& a) {
  const bool paper = a.harris.paper();
  ModelTrainingOptions o;
  o.topics = a.topics;
  o.run = a.run;
  o.run.harris = a.harris.resolved();
  o.run.tracker = a.tracker.resolved(paper);
  if (paper) {
    const TrainingRunOptions rule = TrainingRunOptions::paper(o.run.harris, o.run.tracker);
    if (!given(a.app, "--recent")) o.run.recent_s = rule.recent_s;
    if (!given(a.app, "--time-aligned")) o.run.time_aligned = rule.time_aligned;
  }
  o.kind = paper && !given(a.app, "--model") ? "svr" : a.model;
  o.velocity = parse_velocity_source(a.velocity);
  o.estimator = a.estimator;
  o.time_offset_us = parse_time_offset_us(a.time_offset);
  o.svr = a.training;
  o.field = a.field;
  std::unique_ptr<Progress> progress;
  std::size_t shown = a.recordings.size();
  const TrainedModel trained = train_model(a.recordings, o, [&](std::size_t r, std::uint64_t n, double f) {
    if (r != shown) {
      if (progress) progress->finish();
      progress = std::make_unique<Progress>("train: " + a.recordings[r], a.quiet || a.json);
      shown = r;
    }
    progress->update(n, f);
  });
  if (progress) progress->finish();
  trained.model->save(a.out);
  nlohmann::json j = trained.report;
  j["out"] = a.out;
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!a.quiet) {
    std::fprintf(stderr, "imd train: %zu samples (%s) → %s (%s model) in %.1f s\n", trained.samples, trained.velocity_source.c_str(),
                 a.out.c_str(), o.kind.c_str(), j["training_seconds"].get<double>());
    if (j.contains("targets"))
      for (const auto& t : j["targets"])
        std::fprintf(stderr, "  %-7s C %-6g gamma %-6g nu %-5g cross-validation RMSE %.3g\n", t["name"].get<std::string>().c_str(),
                     t["c"].get<double>(), t["gamma"].get<double>(), t["nu"].get<double>(), t["cv_rmse"].get<double>());
  }
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand("train", "learn the ego-motion model (a flow field by default; --model svr: the paper's five nu-SVR regressors) from recordings of a static scene");
  sub->add_option("REC", args->recordings, "recordings: folders of events plus joints.txt (encoders) or imu.txt (gyro), or ROS bags")
      ->required()
      ->check(CLI::ExistingPath);
  add_bag_topic_options(*sub, args->topics);
  sub->add_option("--out", args->out, "the model folder to write")->required();
  add_training_options(*sub, args->training, args->run);
  sub->add_option("--model", args->model,
                  "flow-field (default): the mean flow as a quadratic field in the position, linear in the velocity (robust "
                  "least squares); svr: the paper's five nu-SVR regressors (--preset paper); svr-position: those with the "
                  "image position as two more inputs")
      ->check(CLI::IsMember({"svr", "svr-position", "flow-field"}));
  sub->add_flag("--time-aligned,!--no-time-aligned", args->run.time_aligned,
                "pair each cluster with the velocity averaged over its fit's span (default; paper: the sample's velocity)");
  add_velocity_options(*sub, args->velocity, args->estimator);
  add_time_offset_option(*sub, args->time_offset);
  add_tracker_options(*sub, args->tracker);
  add_harris_options(*sub, args->harris);
  add_threads_option(*sub, args->run.corner_threads);
  sub->add_flag("--json", args->json, "print the model's report as JSON");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  args->app = sub;
  sub->callback([args] { run_train(*args); });
}

}  // namespace imd::cli
