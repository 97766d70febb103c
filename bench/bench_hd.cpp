// Throughput and memory at the ATIS's 304x240 and Prophesee's 640x480 and 1280x720: for each
// size, SECONDS of test-hand-130 seen by that sensor (sim::resized: the same view, so the events
// per second grow about as the pixels) and a flow-field model trained on TRAIN seconds of `train`
// at that size. Timed, interleaved round by round, on the events held in memory: the pipeline as
// imd run runs it (CPU corners on every core, stages overlapped across packets of 65,536, the
// object stage on) and the corner stage alone (every core, one thread), each against the
// 304x240 one of the same run. Memory: the heap each per-pixel stage takes when built (glibc's
// mallinfo2, before and after: the corner surfaces, the tracker's grid, the object stage's
// grids), per pixel; the pipeline's heap after the recording; and the peak RSS of a fresh
// process running the pipeline over the recording streamed from its file.
//
//   build/bin/bench_hd [--seconds S] [--train-seconds S] [--rounds R] [--json FILE] [--dir DIR --keep]

#include <fcntl.h>
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "bench_harness.hpp"
#include "corners/cpu_detector.hpp"
#include "egomotion/flow_field_model.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "objects/object_segmenter.hpp"
#include "parallel/worker_pool.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"
#include "tracking/corner_tracker.hpp"

extern char** environ;

namespace imd::bench {
namespace {

constexpr std::size_t kPacket = 65536;  // imd run's block

struct Sensor {
  std::string name;  // "1280x720"
  SensorGeometry geometry;
  std::string dir;  // DIR/NAME: train/, test/, model/
  EventBuffer events;
  std::vector<VelocitySample> velocities;
  std::uint64_t pixels() const { return std::uint64_t{geometry.width} * geometry.height; }
};

std::vector<VelocitySample> encoder_velocities(const std::string& recording) {
  return recording_velocities(RecordingPaths{recording}, VelocitySourceKind::encoders, {}).samples;
}

// The recordings and the model, unless an earlier run with --keep left them.
void prepare(Sensor& s, double test_seconds, double train_seconds) {
  const auto simulate_once = [&](const std::string& preset, double seconds, const std::string& out) {
    if (std::filesystem::exists(out + "/meta.json")) return;
    sim::SimulationConfig c = sim::resized(sim::preset_config(preset), static_cast<int>(s.geometry.width), static_cast<int>(s.geometry.height));
    c.duration_s = seconds;
    std::fprintf(stderr, "bench_hd: simulating %g s of %s at %s\n", seconds, preset.c_str(), s.name.c_str());
    sim::simulate(c, out);
  };
  simulate_once("train", train_seconds, s.dir + "/train");
  simulate_once("test-hand-130", test_seconds, s.dir + "/test");
  if (!std::filesystem::exists(s.dir + "/model/model.json")) {
    NativeReader train(s.dir + "/train/events.imdev");
    TrainingRunSummary summary;
    const auto samples = collect_training_samples(train, encoder_velocities(s.dir + "/train"), {}, summary);
    FlowFieldModel::train(samples, s.geometry, {}).save(s.dir + "/model");
  }
  NativeReader test(s.dir + "/test/events.imdev");
  EventBuffer block(kPacket);
  while (const std::size_t n = test.read(block)) s.events.insert(s.events.end(), block.begin(), block.begin() + static_cast<long>(n));
  s.velocities = encoder_velocities(s.dir + "/test");
}

// imd run's pipeline: CPU corners on every core, overlapped across packets, the object stage on.
std::unique_ptr<IndependentMotionPipeline> run_pipeline(const Sensor& s, unsigned threads) {
  auto p = std::make_unique<IndependentMotionPipeline>(make_cpu_detector(s.geometry, {}, threads).detector, s.geometry, TrackerParameters{},
                                                       load_flow_predictor(s.dir + "/model"), ClassifierOptions{});
  p->set_overlap(true);
  p->set_deferred(true);
  p->set_objects(ObjectParameters{}.scaled_to(s.geometry));  // as imd run on this sensor
  for (const VelocitySample& v : s.velocities) p->push_velocity(v);
  return p;
}

template <typename Feed>
void in_packets(std::size_t n, Feed&& feed) {
  for (std::size_t i = 0; i < n; i += kPacket) feed(i, std::min(kPacket, n - i));
}

// The sensor's recording through `pipeline` in packets, to its end.
void stream_through(IndependentMotionPipeline& pipeline, const Sensor& s) {
  PipelineOutput out;
  in_packets(s.events.size(), [&](std::size_t i, std::size_t n) {
    out.clear();
    pipeline.process(EventSpan(s.events).subspan(i, n), out);
  });
  out.clear();
  pipeline.finish(out);
}

// Bytes of heap in use (small blocks and mmapped ones).
std::size_t heap_in_use() {
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
}

template <typename Build>
std::size_t heap_of(Build&& build) {
  const std::size_t before = heap_in_use();
  auto built = build();
  return heap_in_use() - before;
}

// The child's side of the peak RSS: the pipeline over the recording streamed from disk.
int report_peak_rss(const std::string& dir, unsigned threads) {
  Sensor s;
  s.dir = dir;
  NativeReader reader(dir + "/test/events.imdev");
  s.geometry = reader.info().geometry;
  s.velocities = encoder_velocities(dir + "/test");
  auto pipeline = run_pipeline(s, threads);
  EventBuffer block(kPacket);
  PipelineOutput out;
  while (const std::size_t n = reader.read(block)) {
    out.clear();
    pipeline->process(EventSpan(block.data(), n), out);
  }
  out.clear();
  pipeline->finish(out);
  // VmHWM, this process image's own peak (getrusage's ru_maxrss would carry the spawning
  // parent's over the exec).
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) std::printf("%s\n", line.substr(6).c_str());  // "  123456 kB"
  return 0;
}

double peak_rss_mib(const std::string& dir, unsigned threads) {
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string(), out = dir + "/rss.txt", t = std::to_string(threads);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> args = {self, "--rss-child", dir, "--threads", t};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  const bool spawned = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ) == 0;
  posix_spawn_file_actions_destroy(&actions);
  if (!spawned || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error("bench_hd: the peak-RSS child failed for " + dir);
  long kib = 0;
  std::ifstream(out) >> kib;
  return static_cast<double>(kib) / 1024;
}

}  // namespace
}  // namespace imd::bench

int main(int argc, char** argv) {
  using namespace imd;
  using namespace imd::bench;
  CLI::App app{"throughput and memory per pixel at 304x240, 640x480 and 1280x720"};
  std::string json_path, dir = "/tmp/imd-bench-hd", rss_child;
  double seconds = 1, train_seconds = 2;
  int rounds = 5;
  unsigned threads = all_cores();
  bool keep = false;
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130 at each size")->check(CLI::Range(0.05, 20.0));
  app.add_option("--train-seconds", train_seconds, "simulated seconds of train at each size, for its model")->check(CLI::Range(0.5, 60.0));
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, "corner threads of the pipeline and the every-core corner stage")->check(CLI::Range(1u, 256u));
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--dir", dir, "scratch folder of the recordings and models");
  app.add_flag("--keep", keep, "keep --dir (a later run with it simulates nothing)");
  app.add_option("--rss-child", rss_child, "")->group("");  // the peak-RSS child: runs the pipeline on DIR
  CLI11_PARSE(app, argc, argv);
  if (!rss_child.empty()) return report_peak_rss(rss_child, threads);

  std::vector<Sensor> sensors;
  for (const SensorGeometry g : {SensorGeometry{304, 240}, SensorGeometry{640, 480}, SensorGeometry{1280, 720}})
    sensors.push_back({g.to_string(), g, dir + "/" + g.to_string(), {}, {}});
  for (Sensor& s : sensors) prepare(s, seconds, train_seconds);

  std::vector<Candidate> candidates;
  for (std::size_t k = 0; k < sensors.size(); ++k) {
    const Sensor& s = sensors[k];
    candidates.push_back({"pipeline (imd run), " + s.name, [&s, threads] {
                            auto pipeline = run_pipeline(s, threads);
                            stream_through(*pipeline, s);
                            return pipeline->statistics().events;
                          }, "pipeline", k == 0});
    for (const unsigned t : {threads, 1u})
      candidates.push_back({"corner stage on " + std::to_string(t) + (t == 1 ? " thread, " : " threads, ") + s.name, [&s, t] {
                              auto corners = make_cpu_detector(s.geometry, {}, t).detector;
                              std::vector<CornerEvent> out;
                              in_packets(s.events.size(), [&](std::size_t i, std::size_t n) {
                                out.clear();
                                corners->process(EventSpan(s.events).subspan(i, n), out);
                              });
                              return std::uint64_t{s.events.size()};
                            }, "corners on " + std::to_string(t), k == 0});
  }
  const std::vector<Result> results = run_interleaved(candidates, rounds);
  std::printf("M events/s, medians of %d rounds, %u threads (ratios to 304x240's of the same run)\n", rounds, threads);
  print_results(results, "M ev/s");

  nlohmann::json memory = nlohmann::json::array();
  std::printf("\n%-9s %8s %10s | heap per pixel, bytes: %8s %8s %8s %8s | %12s %12s | %s\n", "sensor", "pixels", "events", "corners",
              "strips", "tracker", "objects", "pipeline", "after run", "peak RSS (fresh process)");
  for (const Sensor& s : sensors) {
    const auto per_pixel = [&](std::size_t bytes) { return static_cast<double>(bytes) / static_cast<double>(s.pixels()); };
    // The strips cut the sensor at their first packet: each corner stage built and fed one.
    std::vector<CornerEvent> corner_out;
    corner_out.reserve(kPacket);
    const auto fed_corners = [&](unsigned t) {
      auto d = make_cpu_detector(s.geometry, {}, t).detector;
      d->process(EventSpan(s.events).first(std::min(kPacket, s.events.size())), corner_out);
      corner_out.clear();
      return d;
    };
    const std::size_t corners = heap_of([&] { return fed_corners(1); });
    const std::size_t strips = heap_of([&] { return fed_corners(threads); });
    const std::size_t tracker = heap_of([&] { return std::make_unique<CornerTracker>(s.geometry, TrackerParameters{}); });
    const std::size_t objects = heap_of([&] { return std::make_unique<ObjectSegmenter>(s.geometry, ObjectParameters{}); });
    const std::size_t before = heap_in_use();
    std::size_t built = 0, after = 0;
    {
      auto pipeline = run_pipeline(s, threads);
      built = heap_in_use() - before;
      stream_through(*pipeline, s);
      after = heap_in_use() - before;
    }
    const double rss = peak_rss_mib(s.dir, threads);
    std::printf("%-9s %8llu %10zu | %31.1f %8.1f %8.1f %8.1f | %9.1f MiB %8.1f MiB | %.1f MiB\n", s.name.c_str(),
                static_cast<unsigned long long>(s.pixels()), s.events.size(), per_pixel(corners), per_pixel(strips),
                per_pixel(tracker), per_pixel(objects),
                static_cast<double>(built) / (1 << 20), static_cast<double>(after) / (1 << 20), rss);
    memory.push_back({{"sensor", s.name}, {"pixels", s.pixels()}, {"events", s.events.size()},
                      {"bytes", {{"corners_1_thread", corners}, {"corners_strips", strips}, {"tracker", tracker}, {"objects", objects},
                                 {"pipeline_built", built}, {"pipeline_after_run", after}}},
                      {"bytes_per_pixel", {{"corners_1_thread", per_pixel(corners)}, {"corners_strips", per_pixel(strips)},
                                           {"tracker", per_pixel(tracker)}, {"objects", per_pixel(objects)},
                                           {"pipeline_built", per_pixel(built)}}},
                      {"peak_rss_mib", rss}});
  }
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "hd"}, {"threads", threads}, {"rounds", rounds}, {"seconds", seconds},
                                               {"results", to_json(results)}, {"memory", memory}}.dump(2);
  if (!keep) std::filesystem::remove_all(dir);
  return 0;
}
