// imd run REC --model MODEL --out DIR: the whole pipeline on a recording (corners on Vulkan by
// default, tracking, classification), streamed in blocks; the labelled flow events and a JSON
// summary with each stage's throughput. A simulated recording's labels score the result.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>

#include <nlohmann/json.hpp>

#include "cli/classifier_options.hpp"
#include "cli/bag_topic_options.hpp"
#include "cli/commands.hpp"
#include "cli/harris_options.hpp"
#include "cli/object_options.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "cli/reorder_window_option.hpp"
#include "cli/threads_option.hpp"
#include "cli/time_offset_option.hpp"
#include "cli/tracker_options.hpp"
#include "cli/velocity_options.hpp"
#include "corner_backend.hpp"
#include "eval/event_scores.hpp"
#include "eval/flow_quality.hpp"
#include "eval/quantile.hpp"
#include "io/atomic_output.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/object_tracks_file.hpp"
#include "io/output_folder.hpp"
#include "io/read_ahead_stream.hpp"
#include "pipeline/flow_oracle.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/realtime_replay.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/source_events.hpp"

namespace imd::cli {

namespace {

struct RunArgs {
  std::string recording, model, out, velocity = "auto", backend = "auto", oracle = "none", time_offset;
  std::size_t batch = 65536;
  unsigned threads = 1;
  HarrisArgs harris;
  TrackerArgs tracker;
  ClassifierArgs classifier;
  ObjectArgs objects;
  AdaptiveWindowParameters estimator;
  BagTopics topics;
  std::int64_t reorder_window_us = kDefaultReorderWindowUs;
  std::string overlap = "on";
  // --live: the recording replayed in real time (times --speed), in packets of --packet, with
  // --latency-budget ("0": none, the latency unbounded).
  bool live = false;
  double speed = 1;
  std::string latency_budget = "20ms", packet = "1ms";
  bool json = false, quiet = false;
};

// Per-event labels and true velocities of a simulated recording: the flow's error and the
// labels at T scored against them (and the truth an oracle needs, a packet ahead).
class TruthScore {
 public:
  explicit TruthScore(const RecordingPaths& paths)
      : labels_path_(paths.labels()), velocity_path_(paths.velocity()), labels_(labels_path_), velocities_(velocity_path_) {}
  // Reads the truth of the next n events.
  void read(std::size_t n) {
    labels_block_.resize(n);
    velocity_block_.resize(n);
    if (labels_.read(labels_block_) != n) throw std::runtime_error(labels_path_ + ": ends before the events");
    if (velocities_.read(velocity_block_) != n) throw std::runtime_error(velocity_path_ + ": ends before the events");
    all_labels_.insert(all_labels_.end(), labels_block_.begin(), labels_block_.end());
    // The labels already matched to events are dropped now and then, so memory stays bounded.
    if (next_ > (1u << 20)) {
      all_labels_.erase(all_labels_.begin(), all_labels_.begin() + static_cast<std::ptrdiff_t>(next_));
      next_ = 0;
    }
  }
  std::span<const ImageVelocity> velocities() const { return velocity_block_; }
  // Every event's label against the truth.
  void add_events(std::span<const SegmentedEvent> events) {
    for (const SegmentedEvent& e : events) {
      if (next_ >= all_labels_.size()) throw std::logic_error("run: more labelled events than truth read");
      event_scores_.add(all_labels_[next_++] == EventLabel::object, e.independent != 0);
    }
  }
  void add(std::span<const CornerEvent> corner_events, std::span<const LabelledEvent> labelled) {
    for_each_source(corner_events, labelled, [](const LabelledEvent& l) { return l.flow.event; },
                    [&](std::size_t i, const LabelledEvent& l) {
                      const bool object = labels_block_[i] == EventLabel::object;
                      if (std::isfinite(l.distance)) (object ? object_d_ : background_d_).push_back(l.distance);
                      flow_quality_.add({l.flow.vx, l.flow.vy}, velocity_block_[i], labels_block_[i]);
                      object_flow_ += object;
                      flow_ += 1;
                      true_positive_ += object && l.independent;
                      false_positive_ += !object && l.independent;
                    });
  }
  nlohmann::json summary() const {
    const std::uint64_t positive = true_positive_ + false_positive_;
    const FlowQuality q = flow_quality_.result();
    return {{"object_flow_events", object_flow_},
            {"background_flow_events", flow_ - object_flow_},
            {"median_distance_background", quantile(background_d_, 0.5)},
            {"median_distance_object", quantile(object_d_, 0.5)},
            {"flow_error",
             {{"background_median", q.background_median_error},
              {"background_p90", q.background_p90_error},
              {"object_median", q.object_median_error},
              {"object_p90", q.object_p90_error}}},
            {"precision", positive ? static_cast<double>(true_positive_) / static_cast<double>(positive) : 0.0},
            {"recall", object_flow_ ? static_cast<double>(true_positive_) / static_cast<double>(object_flow_) : 0.0}};
  }
  // Over every event (the object stage's labels), where it ran.
  nlohmann::json event_summary() const {
    return {{"precision", event_scores_.precision()},
            {"recall", event_scores_.recall()},
            {"f1", event_scores_.f1()},
            {"iou", event_scores_.iou()}};
  }

 private:
  std::string labels_path_, velocity_path_;
  EventArrayReader<EventLabel> labels_;
  EventArrayReader<ImageVelocity> velocities_;
  std::vector<EventLabel> labels_block_;
  std::vector<ImageVelocity> velocity_block_;
  std::vector<float> background_d_, object_d_;
  FlowQualityMeter flow_quality_;
  std::uint64_t flow_ = 0, object_flow_ = 0, true_positive_ = 0, false_positive_ = 0;
  std::vector<EventLabel> all_labels_;  // the truth of events read and not yet matched to labels, from next_
  std::size_t next_ = 0;
  EventScores event_scores_;
};

// "avx-512 on 2 threads", "vulkan on NVIDIA ...".
std::string backend_summary(const vk::CornerBackend& b) {
  if (b.name == "vulkan") return "vulkan on " + b.device;
  return b.name + " on " + std::to_string(b.threads) + " thread" + (b.threads > 1 ? "s" : "");
}

nlohmann::json stage(double seconds, std::uint64_t items) {
  return {{"seconds", seconds}, {"mev_per_s", static_cast<double>(items) / std::max(seconds, 1e-9) / 1e6}};
}

void run_pipeline(const RunArgs& a) {
  OutputFolder folder(a.out, "run.json");
  std::unique_ptr<FlowPredictor> model = load_flow_predictor(a.model);
  const std::string model_kind = model->kind();
  const ClassifierOptions classifier = a.classifier.resolved(a.harris.paper());
  const bool use_oracle = a.oracle == "flow";
  if (use_oracle && a.live) throw std::invalid_argument("--oracle needs each packet's truth before its run, which a live replay does not wait for: leave out --live");
  const RecordingPaths paths{a.recording, a.topics, a.reorder_window_us};
  const RecordingVelocities velocities = recording_velocities(paths, parse_velocity_source(a.velocity), a.estimator, parse_time_offset_us(a.time_offset));
  std::unique_ptr<ReorderingStream> opened = open_recording_events(paths);
  const ReorderCounts& reordered = opened->counts();  // final once the stream has ended
  std::unique_ptr<EventStream> events = std::move(opened);
  const SensorGeometry g = events->info().geometry;
  vk::CornerBackend backend = vk::open_corner_backend(vk::parse_corner_backend(a.backend), g, a.harris.resolved(), a.batch, a.threads);
  if (!backend.fallback_reason.empty())
    std::fprintf(stderr, "imd run: warning: no Vulkan device (%s); corners on the CPU (%s)\n", backend.fallback_reason.c_str(),
                 backend.name.c_str());
  IndependentMotionPipeline pipeline(std::move(backend.detector), g, a.tracker.resolved(a.harris.paper()), std::move(model), classifier);
  const bool objects = a.objects.enabled(a.harris.paper());
  if (objects) pipeline.set_objects(a.objects.for_sensor(g));
  // Overlapping pays everywhere: on a GPU or on fewer threads than cores tracking takes a free
  // core, and with strips on all cores the other threads score the strips while this one tracks
  // (measured: docs/benchmarks.md). Reading ahead comes with it: reading is a stage too.
  const bool overlap = a.overlap != "off";
  pipeline.set_overlap(overlap);
  if (overlap) events = std::make_unique<ReadAheadStream>(std::move(events));
  // The readers give every sample of a log the same width, so the first tells.
  if (!velocities.samples.empty() && static_cast<int>(velocities.samples.front().v.size()) != pipeline.input_dimensions())
    throw std::runtime_error(a.recording + ": " + std::to_string(velocities.samples.front().v.size()) + " velocity values (" +
                             velocities.source + "), the model in " + a.model + " takes " + std::to_string(pipeline.input_dimensions()));
  for (const VelocitySample& v : velocities.samples) pipeline.push_velocity(v);
  std::unique_ptr<TruthScore> truth;
  if (std::filesystem::exists(paths.labels()) && std::filesystem::exists(paths.velocity())) truth = std::make_unique<TruthScore>(paths);
  if (use_oracle && !truth)
    throw std::runtime_error(a.recording + ": the flow oracle needs a simulated recording's labels.imdarr and velocity.imdarr");
  FlowOracle oracle;
  if (use_oracle) pipeline.set_flow_hook([&](std::span<FlowEvent> flow) { oracle.apply(pipeline.corner_events(), flow); });
  // The overlap runs on across packets, each packet's last chunk tracked beside the next one's
  // corners, except where the labels are paired with the packet's own truth (the oracle's too:
  // it needs the truth).
  // Live, a held-back chunk would come out a packet late.
  const bool deferred = overlap && !truth && !a.live;
  pipeline.set_deferred(deferred);
  const double budget_s = static_cast<double>(parse_duration_us(a.latency_budget)) * 1e-6;
  if (a.live) pipeline.set_latency_budget(budget_s);
  EventArrayWriter<LabelledEvent> writer(folder.file("labelled.imdlab"));
  // The object stage's files, written beside it where it runs.
  std::optional<EventArrayWriter<EventLabel>> event_labels;
  std::optional<EventArrayWriter<ObjectId>> event_objects;
  std::optional<ObjectTracksWriter> tracks;
  if (objects) {
    event_labels.emplace(folder.file("event_labels.imdarr"));
    event_objects.emplace(folder.file("event_objects.imdarr"));
    tracks.emplace(folder.file("objects.csv"));
  }
  std::vector<EventLabel> label_block;
  std::vector<ObjectId> object_block;
  const auto write_output = [&](const PipelineOutput& o) {
    writer.write(o.flow);
    if (!objects) return;
    label_block.resize(o.events.size());
    object_block.resize(o.events.size());
    for (std::size_t i = 0; i < o.events.size(); ++i) {
      label_block[i] = o.events[i].independent ? EventLabel::object : EventLabel::background;
      object_block[i] = o.events[i].object;
    }
    event_labels->write(label_block);
    event_objects->write(object_block);
    tracks->write(o.objects);
    if (truth) truth->add_events(o.events);
  };
  Progress progress("run", a.quiet || a.json);
  EventBuffer block(1 << 16);
  PipelineOutput labelled;
  double reading_seconds = 0;
  const Stopwatch wall;
  std::optional<ReplaySummary> replayed;
  if (a.live) {
    // One row per packet: what it held, whether it was shed, how long its labels took.
    std::ofstream packets(folder.file("packets.csv"));
    packets << "first_t_us,last_t_us,events,shed_level,shed_events,waited_ms,latency_ms\n";
    RealtimeReplay replay({a.speed, parse_duration_us(a.packet)});
    replayed = replay.run(*events, pipeline, [&](const ReplayPacket& p, const PipelineOutput& o) {
      if (truth) {
        truth->read(p.events);
        truth->add(pipeline.corner_events(), o.flow);
      }
      write_output(o);
      packets << p.first_t << ',' << p.last_t << ',' << p.events << ',' << static_cast<int>(p.shed_level) << ',' << p.shed_events << ',' << p.waited_s * 1e3 << ','
              << p.latency_s * 1e3 << '\n';
      progress.update(pipeline.statistics().events, events->fraction_done());
    });
    if (!packets.flush()) throw std::runtime_error(folder.file("packets.csv") + ": cannot write");
  }
  while (!a.live) {
    const Stopwatch reading;
    const std::size_t n = events->read(block);
    reading_seconds += reading.seconds();
    if (n == 0) break;
    labelled.clear();
    if (truth) {
      truth->read(n);
      oracle.begin_packet(truth->velocities());
    }
    pipeline.process(EventSpan(block.data(), n), labelled);
    if (truth) truth->add(pipeline.corner_events(), labelled.flow);
    write_output(labelled);
    progress.update(pipeline.statistics().events, events->fraction_done());
  }
  labelled.clear();
  pipeline.finish(labelled);
  write_output(labelled);
  writer.commit();
  if (objects) {
    event_labels->commit();
    event_objects->commit();
    tracks->commit();
  }
  progress.finish();
  const PipelineStatistics& s = pipeline.statistics();
  nlohmann::json j = {{"recording", a.recording},
                      {"input",
                       {{"events_file", paths.events()},
                        {"reorder_window_us", a.reorder_window_us},
                        {"reordered_events", reordered.events},
                        {"max_reorder_us", reordered.max_step_us}}},
                      {"model", a.model},
                      {"labelled", a.out + "/labelled.imdlab"},
                      {"preset", a.harris.preset},
                      {"model_kind", model_kind},
                      {"oracle", a.oracle},
                      {"threshold", classifier.threshold},
                      {"time_aligned", classifier.time_aligned},
                      {"fit_covariance", classifier.fit_covariance},
                      {"velocity_source", velocities.source},
                      {"time_offset_us", parse_time_offset_us(a.time_offset)},
                      {"backend", backend.name},
                      {"device", backend.device},
                      {"threads", backend.threads},
                      {"overlap", overlap},
                      {"deferred", deferred},
                      {"objects", objects},
                      {"backend_reason", backend.reason},
                      {"events", s.events},
                      {"corner_events", s.corner_events},
                      {"flow_events", s.flow_events},
                      {"independent_events", s.independent_events},
                      {"velocity_samples", s.velocity_samples},
                      {"seconds", wall.seconds()},
                      {"mev_per_s", static_cast<double>(s.events) / std::max(wall.seconds(), 1e-9) / 1e6},
                      // Each stage's rate is over its own input: events, corner events, flow events.
                      {"stages",
                       {{"reading", stage(reading_seconds, s.events)},
                        {"corners", stage(s.corner_seconds, s.events)},
                        {"tracking", stage(s.tracking_seconds, s.corner_events)},
                        {"classification", stage(s.classification_seconds, s.flow_events)}}}};
  if (replayed) {
    const ReplaySummary& r = *replayed;
    j["live"] = {{"speed", a.speed},
                 {"packet_us", parse_duration_us(a.packet)},
                 {"latency_budget_s", budget_s},
                 {"packets", r.packets},
                 {"shed_packets", r.shed_packets()},
                 {"packets_at_shed_level", r.packets_at_level},
                 {"shed_events", r.shed_events},
                 {"thinned_events", s.thinned_events},
                 {"passed_events", s.passed_events},
                 {"shed_share", r.events ? static_cast<double>(r.shed_events) / static_cast<double>(r.events) : 0.0},
                 {"input_mev_per_s", r.input_rate / 1e6},
                 {"achieved_mev_per_s", r.achieved_rate / 1e6},
                 {"latency_s", {{"p50", r.latency.quantile(0.5)}, {"p99", r.latency.quantile(0.99)}, {"max", r.latency.max()}}},
                 {"packets_csv", a.out + "/packets.csv"}};
    j["stages"]["shed"] = stage(s.shed_seconds, s.shed_events);
  }
  if (const ObjectStatistics* o = pipeline.object_statistics()) {
    j["stages"]["objects"] = stage(s.object_seconds, s.events);
    j["event_labels"] = a.out + "/event_labels.imdarr";
    j["event_objects"] = a.out + "/event_objects.imdarr";
    j["objects_csv"] = a.out + "/objects.csv";
    j["evidence_events"] = o->evidence_events;
    j["event_independent"] = o->independent_events;
    j["tracks"] = o->tracks;
  }
  if (truth) {
    j["truth"] = truth->summary();
    if (objects) j["truth"]["events"] = truth->event_summary();
  }
  write_file_atomically(folder.file("run.json"), j.dump(2) + "\n");
  folder.commit();
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!a.quiet) {
    std::fprintf(stderr, "imd run: %llu events, %llu corner events (%s; %s), %llu flow events, %llu labelled independent (T = %g); %.2f M ev/s\n",
                 static_cast<unsigned long long>(s.events), static_cast<unsigned long long>(s.corner_events),
                 backend_summary(backend).c_str(), backend.reason.c_str(),
                 static_cast<unsigned long long>(s.flow_events), static_cast<unsigned long long>(s.independent_events), classifier.threshold,
                 j["mev_per_s"].get<double>());
    if (truth)
      std::fprintf(stderr, "  median distance: background %.2f, object %.2f; precision %.1f %%, recall %.1f %%\n",
                   j["truth"]["median_distance_background"].get<double>(), j["truth"]["median_distance_object"].get<double>(),
                   100 * j["truth"]["precision"].get<double>(), 100 * j["truth"]["recall"].get<double>());
    if (replayed)
      std::fprintf(stderr, "  live at %g× real time: latency p50 %.1f ms, p99 %.1f ms (budget %s); %llu of %llu packets shed (%.1f %% of the events)\n",
                   a.speed, 1e3 * replayed->latency.quantile(0.5), 1e3 * replayed->latency.quantile(0.99),
                   budget_s > 0 ? a.latency_budget.c_str() : "none", static_cast<unsigned long long>(replayed->shed_packets()),
                   static_cast<unsigned long long>(replayed->packets), 100 * j["live"]["shed_share"].get<double>());
    std::fprintf(stderr, "  wrote %s/labelled.imdlab and %s/run.json\n", a.out.c_str(), a.out.c_str());
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "the whole pipeline: label a recording's events ego-motion or independent motion");
  sub->add_option("REC", args->recording, "a recording: a folder of events plus joints.txt or imu.txt, or a ROS bag with events and sensor_msgs/JointState or Imu")->required()->check(CLI::ExistingPath);
  add_bag_topic_options(*sub, args->topics);
  add_reorder_window_option(*sub, args->reorder_window_us);
  sub->add_option("--model", args->model, "a model folder from imd train")->required();
  sub->add_option("--out", args->out, "folder for labelled.imdlab (the labelled flow events) and run.json")->required();
  sub->add_option("--backend", args->backend,
                  "corner stage: auto (default: Vulkan on a GPU, else the CPU path on all cores; lavapipe is no GPU), vulkan (the "
                  "CPU with a warning when there is no device) or cpu")
      ->check(CLI::IsMember({"auto", "vulkan", "cpu"}));
  add_threads_option(*sub, args->threads);
  sub->add_option("--overlap", args->overlap,
                  "on (default; auto is the same): read ahead, and find the next chunk's corners while this one is tracked "
                  "and classified (the strips' threads taking the strips' chunks where the strips take every core), across packets "
                  "too unless the recording's truth is scored; off: one stage after the other. The same labels either way")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  sub->add_option("--batch", args->batch, "events per Vulkan batch (a transport unit: results do not depend on it)")
      ->check(integer_within(1, 65535 * 64));
  sub->add_option("--oracle", args->oracle,
                  "for attribution on a simulated recording: flow (its true velocities in place of the tracked ones); none (default)")
      ->check(CLI::IsMember({"none", "flow"}));
  add_classifier_options(*sub, args->classifier);
  add_object_options(*sub, args->objects);
  add_velocity_options(*sub, args->velocity, args->estimator);
  add_time_offset_option(*sub, args->time_offset);
  add_tracker_options(*sub, args->tracker);
  add_harris_options(*sub, args->harris);
  CLI::Option* live = sub->add_flag("--live", args->live,
                "replay the recording in real time, as a camera hands it over, in packets (--packet) at --speed times real time, "
                "within --latency-budget; run.json's live part and packets.csv say what was shed and how late the labels were");
  sub->add_option("--speed", args->speed, "with --live: times real time (e.g. 4 to hand the events over four times faster)")
      ->check(number_within(1e-3, 1e6, "x"))
      ->needs(live);
  add_duration_option(*sub, "--latency-budget", args->latency_budget,
                      "with --live: a packet that would be labelled later than this after its first event arrived is shed (no "
                      "corners, labels from the objects as they stand; docs/live.md); 0: no budget, nothing shed (default 20ms)",
                      0, 10'000'000)
      ->needs(live);
  add_duration_option(*sub, "--packet", args->packet, "with --live: wall time between packets handed over, the driver's period (default 1ms; each holds that times --speed of event time)", 1, 10'000'000)
      ->needs(live);
  sub->add_flag("--json", args->json, "print the JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_pipeline(*args); });
}

}  // namespace imd::cli
