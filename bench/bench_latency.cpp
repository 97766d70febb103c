// The pipeline live: a simulated test recording replayed in real time at a fixed input rate
// (1 M ev/s by default: event i arrives i µs after the start, its timestamp and the velocity
// samples' compressed to match), in packets of 1 ms as a camera driver hands them over. For
// each event, the latency from its arrival (and from its packet's hand-over) to its label,
// median and 99th percentile, per corner backend (the CPU path on one thread and on all cores, and Vulkan). A backend that cannot keep up falls
// behind: its latency grows with the run, and the achieved rate says so.
//
//   build/bin/bench_latency [--rate EV_PER_S] [--packet-us US] [--seconds S] [--json FILE]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_scene.hpp"
#include "corner_backend.hpp"
#include "eval/quantile.hpp"
#include "io/native_format.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  using namespace imd;
  CLI::App app{"pipeline latency, live replay at a fixed input rate"};
  std::string json_path, dir = "/tmp/imd-bench-latency";
  double rate = 1e6, seconds = 3;
  std::int64_t packet_us = 1000;
  app.add_option("--rate", rate, "input events per second")->check(CLI::PositiveNumber);
  app.add_option("--packet-us", packet_us, "µs of input per packet")->check(CLI::PositiveNumber);
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130 to replay")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  // A model from 5 s of the static scene (a small grid: the model's quality does not change the latency).
  bench::simulate_scene(dir, seconds);
  const auto velocities_of = bench::encoder_velocities_of;
  NativeReader train_events(dir + "/train/events.imdev");
  TrainingRunSummary summary;
  TrainingOptions options;
  options.folds = 2, options.c_grid = {10}, options.gamma_grid = {1}, options.nu_grid = {0.5};
  EgoMotionModel::train(collect_training_samples(train_events, velocities_of(dir + "/train"), {}, summary), options).save(dir + "/model");

  // The input re-timed to the rate: event i at i / rate seconds.
  NativeReader reader(dir + "/test/events.imdev");
  const SensorGeometry g = reader.info().geometry;
  EventBuffer events(reader.event_count());
  events.resize(reader.read(events));
  const double us_per_event = 1e6 / rate;
  const std::int64_t t0 = events.front().t, t_last = events.back().t;
  const double squeeze = static_cast<double>(events.size()) * us_per_event / static_cast<double>(std::max<std::int64_t>(t_last - t0, 1));
  for (std::size_t i = 0; i < events.size(); ++i) events[i].t = static_cast<std::int64_t>(static_cast<double>(i) * us_per_event);
  std::vector<VelocitySample> velocities = velocities_of(dir + "/test");
  for (VelocitySample& v : velocities) v.t = static_cast<std::int64_t>(static_cast<double>(v.t - t0) * squeeze);

  nlohmann::json results = nlohmann::json::array();
  // The CPU path on one thread and on all cores, and Vulkan.
  const std::vector<std::pair<vk::CornerBackendKind, unsigned>> backends = {
      {vk::CornerBackendKind::cpu, 1u}, {vk::CornerBackendKind::cpu, all_cores()}, {vk::CornerBackendKind::vulkan, 1u}};
  for (const auto& [kind, threads] : backends) {
    const auto packet_events = static_cast<std::size_t>(std::max(1.0, static_cast<double>(packet_us) / us_per_event));
    vk::CornerBackend backend = vk::open_corner_backend(kind, g, {}, packet_events, threads);
    if (!backend.fallback_reason.empty()) {
      std::fprintf(stderr, "bench_latency: no Vulkan device (%s); skipped\n", backend.fallback_reason.c_str());
      continue;
    }
    IndependentMotionPipeline pipeline(std::move(backend.detector), g, {}, load_flow_predictor(dir + "/model"), {});
    std::vector<double> from_arrival, from_handover;
    std::vector<LabelledEvent> labelled;
    std::size_t next_sample = 0;
    const Clock::time_point start = Clock::now();
    for (std::size_t i = 0; i < events.size();) {
      const std::size_t n = std::min(packet_events, events.size() - i);
      const std::int64_t packet_end = events[i + n - 1].t;
      // The packet is handed over when its last event has arrived.
      const Clock::time_point handover = start + std::chrono::microseconds(packet_end + 1);
      std::this_thread::sleep_until(handover);
      const Clock::time_point taken = std::max(Clock::now(), handover);
      while (next_sample < velocities.size() && velocities[next_sample].t <= packet_end) pipeline.push_velocity(velocities[next_sample++]);
      labelled.clear();
      pipeline.process(EventSpan(events).subspan(i, n), labelled);
      const Clock::time_point done = Clock::now();
      const double processing = std::chrono::duration<double, std::micro>(done - taken).count();
      const double waited = std::chrono::duration<double, std::micro>(taken - handover).count();
      for (const LabelledEvent& l : labelled) {
        from_handover.push_back(waited + processing);
        from_arrival.push_back(std::chrono::duration<double, std::micro>(done - (start + std::chrono::microseconds(l.flow.event.t))).count());
      }
      i += n;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const nlohmann::json r = {{"backend", backend.name},
                              {"device", backend.device},
                              {"threads", backend.threads},
                              {"events", events.size()},
                              {"labelled_events", from_arrival.size()},
                              {"input_rate_mev_per_s", rate / 1e6},
                              {"achieved_rate_mev_per_s", static_cast<double>(events.size()) / wall / 1e6},
                              {"packet_us", packet_us},
                              {"latency_from_arrival_us", {{"median", quantile(from_arrival, 0.5)}, {"p99", quantile(from_arrival, 0.99)}}},
                              {"latency_from_handover_us", {{"median", quantile(from_handover, 0.5)}, {"p99", quantile(from_handover, 0.99)}}}};
    std::printf("%-9s %2u thr %-34s input %.2f M ev/s, achieved %.2f; latency from arrival median %.0f µs, p99 %.0f µs; from hand-over median %.0f, p99 %.0f\n",
                backend.name.c_str(), backend.threads, backend.device.c_str(), rate / 1e6, r["achieved_rate_mev_per_s"].get<double>(),
                r["latency_from_arrival_us"]["median"].get<double>(), r["latency_from_arrival_us"]["p99"].get<double>(),
                r["latency_from_handover_us"]["median"].get<double>(), r["latency_from_handover_us"]["p99"].get<double>());
    results.push_back(r);
  }
  if (!json_path.empty()) std::ofstream(json_path) << results.dump(2) << "\n";
  return 0;
}
