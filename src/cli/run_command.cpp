// imd detect REC --model MODEL --out LABELLED: corners, tracking and classification on a
// recording; flow events labelled ego-motion or independent motion. A simulated recording's
// labels score the result.

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "classify/mahalanobis_classifier.hpp"
#include "cli/commands.hpp"
#include "cli/harris_options.hpp"
#include "cli/progress.hpp"
#include "cli/tracker_options.hpp"
#include "cli/velocity_options.hpp"
#include "corners/cpu_detector.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/source_events.hpp"
#include "pipeline/velocity_schedule.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd::cli {

namespace {

struct DetectArgs {
  std::string recording, model, out, velocity = "auto";
  double threshold = 4;
  HarrisArgs harris;
  TrackerParameters tracker;
  AdaptiveWindowParameters estimator;
  bool json = false, quiet = false;
};

double median(std::vector<float> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

void run_detect(const DetectArgs& a) {
  const EgoMotionModel model = EgoMotionModel::load(a.model);
  const RecordingPaths paths{a.recording};
  const RecordingVelocities velocities = recording_velocities(paths, parse_velocity_source(a.velocity), a.estimator);
  if (!velocities.samples.empty() && static_cast<int>(velocities.samples.front().v.size()) != model.input_dimensions())
    throw std::runtime_error(a.recording + ": " + std::to_string(velocities.samples.front().v.size()) + " velocity values (" +
                             velocities.source + "), the model takes " + std::to_string(model.input_dimensions()));
  auto events = open_event_reader(paths.events());
  const SensorGeometry g = events->info().geometry;
  CpuDetector corners = make_cpu_detector(g, a.harris.resolved());
  CornerTracker tracker(g, a.tracker);
  MahalanobisClassifier classifier(model, a.threshold);
  VelocitySchedule schedule(velocities.samples);
  std::unique_ptr<EventArrayReader<EventLabel>> truth;
  if (std::filesystem::exists(paths.labels())) truth = std::make_unique<EventArrayReader<EventLabel>>(paths.labels());
  EventArrayWriter<LabelledEvent> writer(a.out);
  Progress progress("detect", a.quiet || a.json);
  EventBuffer block(1 << 16);
  std::vector<EventLabel> labels(block.size());
  std::vector<CornerEvent> corner_events;
  std::vector<FlowEvent> flow;
  std::vector<LabelledEvent> labelled;
  std::vector<float> background_d, object_d;
  std::uint64_t events_in = 0, independent = 0, true_positive = 0, false_positive = 0, object_flow = 0;
  const Stopwatch wall;
  const auto feed = [&](std::span<const CornerEvent> run) {
    flow.clear();
    tracker.process(run, flow);
    classifier.process(flow, labelled);
  };
  const auto on_sample = [&](const VelocitySample& v) {
    tracker.advance_to(v.t);
    classifier.set_velocity(v.v);
  };
  while (const std::size_t n = events->read(block)) {
    corner_events.clear();
    labelled.clear();
    corners.detector->process(EventSpan(block.data(), n), corner_events);
    schedule.run(corner_events, feed, on_sample);
    if (truth) {
      if (truth->read(std::span(labels).first(n)) != n) throw std::runtime_error(paths.labels() + ": ends before the events");
      for_each_source(std::span<const CornerEvent>(corner_events), std::span<const LabelledEvent>(labelled),
                      [](const LabelledEvent& l) { return l.flow.event; },
                      [&](std::size_t i, const LabelledEvent& l) {
                        const bool object = labels[i] == EventLabel::object;
                        if (std::isfinite(l.distance)) (object ? object_d : background_d).push_back(l.distance);
                        object_flow += object;
                        true_positive += object && l.independent;
                        false_positive += !object && l.independent;
                      });
    }
    for (const LabelledEvent& l : labelled) independent += l.independent;
    writer.write(labelled);
    events_in += n;
    progress.update(events_in, events->fraction_done());
  }
  writer.commit();
  progress.finish();
  const auto& s = tracker.statistics();
  nlohmann::json j = {{"recording", a.recording},
                      {"model", a.model},
                      {"out", a.out},
                      {"threshold", a.threshold},
                      {"velocity_source", velocities.source},
                      {"events", events_in},
                      {"corner_events", s.corner_events},
                      {"flow_events", s.flow_events},
                      {"independent_events", independent},
                      {"seconds", wall.seconds()},
                      {"mev_per_s", static_cast<double>(events_in) / std::max(wall.seconds(), 1e-9) / 1e6}};
  if (truth) {
    const std::uint64_t labelled_positive = true_positive + false_positive;
    j["truth"] = {{"object_flow_events", object_flow},
                  {"background_flow_events", s.flow_events - object_flow},
                  {"median_distance_background", median(background_d)},
                  {"median_distance_object", median(object_d)},
                  {"precision", labelled_positive ? static_cast<double>(true_positive) / static_cast<double>(labelled_positive) : 0.0},
                  {"recall", object_flow ? static_cast<double>(true_positive) / static_cast<double>(object_flow) : 0.0}};
  }
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!a.quiet) {
    std::fprintf(stderr, "imd detect: %llu flow events, %llu labelled independent (T = %g)\n",
                 static_cast<unsigned long long>(s.flow_events), static_cast<unsigned long long>(independent), a.threshold);
    if (truth)
      std::fprintf(stderr, "  median distance: background %.2f, object %.2f; precision %.1f %%, recall %.1f %%\n",
                   j["truth"]["median_distance_background"].get<double>(), j["truth"]["median_distance_object"].get<double>(),
                   100 * j["truth"]["precision"].get<double>(), 100 * j["truth"]["recall"].get<double>());
  }
}

}  // namespace

void add_detect_command(CLI::App& app) {
  auto args = std::make_shared<DetectArgs>();
  CLI::App* sub = app.add_subcommand("detect", "label flow events ego-motion or independent motion with a trained model");
  sub->add_option("REC", args->recording, "a recording folder: events plus joints.txt or imu.txt")->required()->check(CLI::ExistingDirectory);
  sub->add_option("--model", args->model, "a model folder from imd train")->required();
  sub->add_option("--out", args->out, "the labelled flow events (.imdlab)")->required();
  sub->add_option("--threshold", args->threshold, "T: Mahalanobis distance above which a flow event is independent motion");
  add_velocity_options(*sub, args->velocity, args->estimator);
  add_tracker_options(*sub, args->tracker);
  add_harris_options(*sub, args->harris);
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_detect(*args); });
}

}  // namespace imd::cli
