// The pipeline live under load: a simulated recording (test-hand-130, with the object stage on)
// replayed as a camera hands it over (pipeline/realtime_replay.hpp: a packet every 1 ms of
// wall time), faster and faster. Its capacity is measured first (the recording's packets back
// to back, median of three runs); then the replay runs at 0.5× to 10× that rate, each rate
// twice: live, with the latency budget (the pipeline sheds what it cannot label in time), and
// without a budget (nothing shed, the latency unbounded). So that each replay lasts about a
// second of wall time at any rate, the recording is looped (each pass shifted in time past the
// last), and the accuracy is scored on the last pass, in the steady state. For each: the
// achieved rate, the latency from each event's arrival to its packet's labels (median, 99th
// percentile), the share of the events shed, and the accuracy kept: precision at 40 % recall
// of the flow labels and the 10 ms windows' object success and false alarms of the event
// labels, against the simulator's truth. JSON, and the curves as a PNG.
//
//   build/bin/bench_latency [--seconds S] [--budget MS] [--multiples M,...] [--backend auto|cpu|vulkan] [--json FILE] [--png FILE]

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_scene.hpp"
#include "corner_backend.hpp"
#include "eval/dense_label_evaluation.hpp"
#include "eval/gnuplot_figure.hpp"
#include "eval/label_evaluation.hpp"
#include "io/event_array_format.hpp"
#include "io/native_format.hpp"
#include "objects/object_parameters.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/realtime_replay.hpp"

namespace {

using namespace imd;

// The recording `passes` times over, each pass `period_us` after the one before.
class LoopedRecording : public EventStream {
 public:
  LoopedRecording(std::string path, int passes, std::int64_t period_us)
      : path_(std::move(path)), passes_(passes), period_us_(period_us), reader_(std::make_unique<NativeReader>(path_)) {}
  const StreamInfo& info() const override { return reader_->info(); }
  std::size_t read(std::span<Event> out) override {
    while (pass_ < passes_) {
      const std::size_t n = reader_->read(out);
      if (n > 0) {
        for (std::size_t i = 0; i < n; ++i) out[i].t += pass_ * period_us_;
        return n;
      }
      if (++pass_ < passes_) reader_ = std::make_unique<NativeReader>(path_);
    }
    return 0;
  }
  double fraction_done() const override { return (pass_ + reader_->fraction_done()) / passes_; }

 private:
  std::string path_;
  int passes_, pass_ = 0;
  std::int64_t period_us_;
  std::unique_ptr<NativeReader> reader_;
};

struct RunResult {
  ReplaySummary replay;
  std::vector<LabelledEvent> flow;
  std::vector<EventLabel> labels;  // one per event
  std::vector<double> ns_per_event_by_level;  // the shed rule's predictions at the end, the caller's last (live only)
};

// The test recording, read once: its events' count and first time, its velocities, and the
// period at which its passes follow each other (1 ms after its last event or velocity sample).
struct TestRecording {
  std::string dir, events_path;
  std::uint64_t events_per_pass = 0;
  std::int64_t t0 = 0, period_us = 0;
  std::vector<VelocitySample> velocities;
  explicit TestRecording(const std::string& bench_dir)
      : dir(bench_dir), events_path(bench_dir + "/test/events.imdev"), velocities(bench::encoder_velocities_of(bench_dir + "/test")) {
    NativeReader reader(events_path);
    events_per_pass = reader.event_count();
    EventBuffer all(events_per_pass);
    all.resize(reader.read(all));
    t0 = all.front().t;
    period_us = std::max(all.back().t, velocities.back().t) - t0 + 1000;
  }
};

// One replay of the test recording, `passes` times over, at `speed` times real time (a huge
// speed: back to back), with `budget_s` (0: none); the last pass's labels kept in memory (so
// that only the pipeline is timed), shifted back onto the recording's times.
RunResult replay_once(const TestRecording& test, vk::CornerBackendKind kind, int passes, double speed, double budget_s) {
  const std::string& dir = test.dir;
  const std::uint64_t events_per_pass = test.events_per_pass;
  const std::int64_t t0 = test.t0, period_us = test.period_us;
  const std::vector<VelocitySample>& velocities = test.velocities;
  LoopedRecording events(test.events_path, passes, period_us);
  const SensorGeometry g = events.info().geometry;
  vk::CornerBackend backend = vk::open_corner_backend(kind, g, {}, 65536, all_cores());
  IndependentMotionPipeline pipeline(std::move(backend.detector), g, {}, load_flow_predictor(dir + "/model"), {});
  pipeline.set_objects(ObjectParameters{});
  pipeline.set_latency_budget(budget_s);
  for (int k = 0; k < passes; ++k)
    for (VelocitySample v : velocities) {
      v.t += k * period_us;
      pipeline.push_velocity(std::move(v));
    }
  RunResult r;
  const std::int64_t last_pass = (passes - 1) * period_us;
  std::uint64_t labelled = 0;
  const std::uint64_t last_first = (static_cast<std::uint64_t>(passes) - 1) * events_per_pass;
  r.labels.reserve(events_per_pass);
  const auto keep = [&](const PipelineOutput& o) {
    for (LabelledEvent l : o.flow)
      if (l.flow.event.t >= t0 + last_pass) {
        l.flow.event.t -= last_pass;
        r.flow.push_back(l);
      }
    for (const SegmentedEvent& s : o.events)
      if (labelled++ >= last_first) r.labels.push_back(s.independent ? EventLabel::object : EventLabel::background);
  };
  RealtimeReplay replay({speed, 1000});
  r.replay = replay.run(events, pipeline, [&](const ReplayPacket&, const PipelineOutput& o) { keep(o); });
  if (const LoadShedder* shedder = pipeline.load_shedder()) {
    for (std::size_t level = 0; level < LoadShedder::kLevels; ++level)
      r.ns_per_event_by_level.push_back(1e9 * shedder->seconds_per_event(static_cast<ShedLevel>(level)));
    r.ns_per_event_by_level.push_back(1e9 * shedder->caller_seconds_per_event());
  }
  PipelineOutput rest;
  pipeline.finish(rest);
  keep(rest);
  return r;
}

// Precision at 40 % recall of the flow labels, and the 10 ms windows' success and false alarms of the event labels.
nlohmann::json accuracy(const std::string& dir, const RunResult& r) {
  LabelEvaluator evaluator(dir + "/test", {});
  evaluator.add(r.flow, "bench_latency");
  const LabelEvaluation flow = evaluator.finish();
  const std::string labels_path = dir + "/event_labels.imdarr";
  EventArrayWriter<EventLabel> writer(labels_path);
  writer.write(r.labels);
  writer.commit();
  DenseEvaluationInputs inputs;
  inputs.recording = dir + "/test";
  inputs.event_labels = labels_path;
  inputs.windows_us = {10000};
  const DenseEvaluation dense = evaluate_dense_labels(inputs);
  return {{"flow_precision_at_40_recall", flow.curve.precision_at_recall(0.4)},
          {"object_window_success", dense.windows.front().success_rate},
          {"false_alarm_windows", dense.windows.front().false_alarm_rate},
          {"event_f1", dense.scores.f1()}};
}

nlohmann::json describe(const RunResult& r) {
  const ReplaySummary& s = r.replay;
  return {{"input_mev_per_s", s.input_rate / 1e6},
          {"achieved_mev_per_s", s.achieved_rate / 1e6},
          {"latency_ms", {{"p50", 1e3 * s.latency.quantile(0.5)}, {"p99", 1e3 * s.latency.quantile(0.99)}, {"max", 1e3 * s.latency.max()}}},
          {"shed_share", s.events ? static_cast<double>(s.shed_events) / static_cast<double>(s.events) : 0.0},
          {"shed_packets", s.shed_packets()},
          {"packets_at_shed_level", s.packets_at_level},
          {"packets", s.packets},
          {"predicted_ns_per_event_by_level", r.ns_per_event_by_level}};
}

void plot(const nlohmann::json& rates, double budget_ms, const std::string& png) {
  std::ostringstream data;
  for (const nlohmann::json& r : rates)
    data << r["multiple"].get<double>() << ' ' << r["live"]["latency_ms"]["p99"].get<double>() << ' '
         << r["unbounded"]["latency_ms"]["p99"].get<double>() << ' ' << 100 * r["live"]["shed_share"].get<double>() << ' '
         << 100 * r["live"]["accuracy"]["object_window_success"].get<double>() << ' '
         << 100 * r["live"]["accuracy"]["flow_precision_at_40_recall"].get<double>() << '\n';
  std::ostringstream script;
  script << "set terminal pngcairo size 1200,500 font 'sans,10'\nset output out\n$d << EOD\n" << data.str() << "EOD\n"
         << "set multiplot layout 1,2 title 'imd live under load (test-hand-130, 1 ms packets)'\n"
         << "set logscale xy\nset xlabel 'input rate / capacity'\nset ylabel 'p99 latency from arrival, ms'\nset grid\nset key top left\n"
         << "plot $d using 1:3 with linespoints title 'no budget', $d using 1:2 with linespoints title 'live, budget " << budget_ms
         << " ms', " << budget_ms << " with lines dashtype 2 title 'budget'\n"
         << "unset logscale y\nset yrange [0:105]\nset ylabel '%'\nset key bottom left\n"
         << "plot $d using 1:4 with linespoints title 'events shed', $d using 1:5 with linespoints title 'object window success', "
         << "$d using 1:6 with linespoints title 'flow precision at 40 % recall'\nunset multiplot\n";
  render_gnuplot_png(script.str(), png);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"the pipeline live under load: latency, shedding and accuracy from 0.5x to 10x its capacity"};
  std::string json_path, png_path, dir = "/tmp/imd-bench-latency", backend_name = "cpu";
  double seconds = 3, budget_ms = 20;
  std::vector<double> multiples = {0.5, 1, 2, 3, 5, 10};
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130 to replay")->check(CLI::Range(0.1, 60.0));
  app.add_option("--budget", budget_ms, "latency budget, ms")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--multiples", multiples, "input rates, as multiples of the measured capacity")->check(CLI::Range(0.01, 1000.0));
  app.add_option("--backend", backend_name, "corner stage: cpu (default: all cores), vulkan or auto")->check(CLI::IsMember({"auto", "cpu", "vulkan"}));
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--png", png_path, "draw the curves here");
  CLI11_PARSE(app, argc, argv);
  const vk::CornerBackendKind kind = vk::parse_corner_backend(backend_name);

  bench::simulate_scene(dir, seconds);
  bench::train_default_model(dir);
  const TestRecording test(dir);
  const std::uint64_t events = test.events_per_pass;
  const double recording_rate = static_cast<double>(events) / seconds;

  // Capacity: the packets back to back (a speed no pipeline keeps up with), the median of three.
  std::vector<double> capacities;
  for (int i = 0; i < 3; ++i) capacities.push_back(replay_once(test, kind, 1, 1e6, 0).replay.achieved_rate);
  std::sort(capacities.begin(), capacities.end());
  const double capacity = capacities[1];
  std::printf("capacity %.2f M ev/s (runs %.2f, %.2f, %.2f); the recording's own rate %.2f M ev/s; budget %g ms\n", capacity / 1e6,
              capacities[0] / 1e6, capacities[1] / 1e6, capacities[2] / 1e6, recording_rate / 1e6, budget_ms);

  nlohmann::json rates = nlohmann::json::array();
  for (const double m : multiples) {
    const double speed = m * capacity / recording_rate;
    // About a second of wall time: the passes of the recording that take at this rate.
    const int passes = std::max(2, static_cast<int>(std::ceil(m * capacity / static_cast<double>(events))));
    nlohmann::json row = {{"multiple", m}, {"speed", speed}, {"passes", passes}};
    for (const bool live : {true, false}) {
      const RunResult r = replay_once(test, kind, passes, speed, live ? budget_ms * 1e-3 : 0);
      nlohmann::json d = describe(r);
      d["accuracy"] = accuracy(dir, r);
      std::printf("%5.1fx %-9s input %6.2f M ev/s, achieved %6.2f; latency p50 %8.2f ms, p99 %8.2f ms; shed %5.1f %%; "
                  "P@40 %.3f, object windows %.3f, false alarms %.3f\n",
                  m, live ? "live" : "no budget", d["input_mev_per_s"].get<double>(), d["achieved_mev_per_s"].get<double>(),
                  d["latency_ms"]["p50"].get<double>(), d["latency_ms"]["p99"].get<double>(), 100 * d["shed_share"].get<double>(),
                  d["accuracy"]["flow_precision_at_40_recall"].get<double>(), d["accuracy"]["object_window_success"].get<double>(),
                  d["accuracy"]["false_alarm_windows"].get<double>());
      row[live ? "live" : "unbounded"] = d;
    }
    rates.push_back(row);
  }
  const nlohmann::json results = {{"recording", "test-hand-130"},
                                  {"seconds", seconds},
                                  {"events", events},
                                  {"budget_ms", budget_ms},
                                  {"backend", backend_name},
                                  {"capacity_mev_per_s", capacity / 1e6},
                                  {"capacity_runs_mev_per_s", {capacities[0] / 1e6, capacities[1] / 1e6, capacities[2] / 1e6}},
                                  {"rates", rates}};
  if (!json_path.empty()) std::ofstream(json_path) << results.dump(2) << "\n";
  if (!png_path.empty()) plot(rates, budget_ms, png_path);
  return 0;
}
