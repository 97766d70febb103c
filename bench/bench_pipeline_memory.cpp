// The C++ library's side of bench/bench_python.py: the pipeline on a recording held in memory,
// fed in packets with every velocity sample pushed first, the corner stage on the CPU path;
// prints the seconds each round's process() calls and finish() took, as JSON. Reading the file
// and building the pipeline are left out, as on the Python side.
//
//   build/bin/bench_pipeline_memory REC --model MODEL [--packet N] [--threads N] [--rounds R]

#include <chrono>
#include <cstdio>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "corner_backend.hpp"
#include "io/event_files.hpp"
#include "io/recording.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"

int main(int argc, char** argv) {
  using namespace imd;
  CLI::App app{"the pipeline on a recording in memory (the C++ baseline of bench_python.py)"};
  std::string recording, model_folder;
  std::size_t packet = 65536;
  unsigned threads = all_cores();
  int rounds = 1;
  app.add_option("REC", recording, "recording folder")->required();
  app.add_option("--model", model_folder, "model folder")->required();
  app.add_option("--packet", packet, "events per process() call")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "CPU corner stage threads")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "rounds")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  const RecordingPaths paths{recording};
  auto reader = open_event_reader(paths.events());
  const SensorGeometry g = reader->info().geometry;
  EventBuffer events, block(1 << 16);
  while (const std::size_t n = reader->read(block)) events.insert(events.end(), block.begin(), block.begin() + static_cast<long>(n));
  const std::vector<VelocitySample> velocities = recording_velocities(paths, VelocitySourceKind::automatic, {}).samples;
  nlohmann::json seconds = nlohmann::json::array(), stages = nlohmann::json::array();
  std::uint64_t labelled_events = 0;
  for (int r = 0; r < rounds; ++r) {
    vk::CornerBackend backend = vk::open_corner_backend(vk::CornerBackendKind::cpu, g, HarrisParameters{}, 65536, threads);
    IndependentMotionPipeline pipeline(std::move(backend.detector), g, TrackerParameters{}, load_flow_predictor(model_folder),
                                       ClassifierOptions{});
    pipeline.set_overlap(threads < all_cores());  // as imd run --overlap auto and imd.Pipeline
    for (const VelocitySample& v : velocities) pipeline.push_velocity(v);
    std::vector<LabelledEvent> labelled;
    const auto start = std::chrono::steady_clock::now();
    labelled_events = 0;
    for (std::size_t i = 0; i < events.size(); i += packet) {
      labelled.clear();
      pipeline.process(EventSpan(events).subspan(i, std::min(packet, events.size() - i)), labelled);
      labelled_events += labelled.size();
    }
    pipeline.finish();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    const PipelineStatistics& s = pipeline.statistics();
    stages.push_back({{"corner_seconds", s.corner_seconds}, {"tracking_seconds", s.tracking_seconds},
                      {"classification_seconds", s.classification_seconds}});
  }
  std::printf("%s\n", nlohmann::json{{"events", events.size()}, {"labelled", labelled_events}, {"seconds", seconds}, {"stages", stages}}.dump().c_str());
  return 0;
}
