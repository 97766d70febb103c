// End-to-end pipeline throughput in M events/s, the way imd run feeds it (packets of 65536 from
// a recording, all velocity samples known): the stages one after the other on one thread (the
// pipeline before the corner stage ran on several), the corner stage on all cores, and the
// overlapped pipeline (reading ahead, the next chunk's corners beside this one's tracking), and
// overlapped across packets as imd run runs it (each packet's last chunk tracked beside the next
// one's first: set_deferred), and that with the object stage (every event labelled, objects
// tracked: imd run's default), each against the reading floor (decoding the file alone) of the
// same run, interleaved round by round. The object stage's share of imd run's time is
// 1 − (its rate) / (the rate without it).
//
//   build/bin/bench_pipeline [--seconds S] [--rounds R] [--json FILE]

#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "bench_scene.hpp"
#include "corners/cpu_detector.hpp"
#include "egomotion/flow_field_model.hpp"
#include "io/native_format.hpp"
#include "io/read_ahead_stream.hpp"
#include "io/recording.hpp"
#include "pipeline/independent_motion_pipeline.hpp"
#include "pipeline/recording_velocities.hpp"
#include "pipeline/training_samples.hpp"
#include "sim/simulator.hpp"

int main(int argc, char** argv) {
  using namespace imd;
  using namespace imd::bench;
  CLI::App app{"end-to-end pipeline throughput: sequential, on all cores, overlapped"};
  std::string json_path, dir = "/tmp/imd-bench-pipeline";
  double seconds = 3;
  int rounds = 5;
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  simulate_scene(dir, seconds);
  train_default_model(dir);
  const std::string events_path = dir + "/test/events.imdev";
  const std::vector<VelocitySample> velocities = encoder_velocities_of(dir + "/test");
  const SensorGeometry g = NativeReader(events_path).info().geometry;

  struct Configuration {
    std::string name;
    unsigned threads;
    bool overlap;
    bool deferred;
    bool objects = false;
  };
  const unsigned cores = all_cores();
  const std::string all = std::to_string(cores) + " threads";
  const std::vector<Configuration> configurations = {{"sequential, corners on 1 thread", 1, false, false},
                                                     {"sequential, corners on " + all, cores, false, false},
                                                     {"overlapped, corners on 1 thread", 1, true, false},
                                                     {"overlapped, corners on " + all, cores, true, false},
                                                     {"overlapped across packets, corners on " + all, cores, true, true},
                                                     {"overlapped across packets with objects (imd run), corners on " + all, cores, true, true, true}};
  std::vector<Candidate> candidates;
  candidates.push_back({"reading floor (decoding alone)", [&] {
                          NativeReader reader(events_path);
                          EventBuffer block(1 << 16);
                          std::uint64_t n = 0;
                          while (const std::size_t k = reader.read(block)) n += k;
                          return n;
                        }, "pipeline", false});
  std::vector<std::uint64_t> labelled_counts(configurations.size());
  for (std::size_t c = 0; c < configurations.size(); ++c) {
    const Configuration& config = configurations[c];
    candidates.push_back({config.name, [&, c, config] {
                            std::unique_ptr<EventStream> reader = std::make_unique<NativeReader>(events_path);
                            if (config.overlap) reader = std::make_unique<ReadAheadStream>(std::move(reader));
                            IndependentMotionPipeline pipeline(make_cpu_detector(g, {}, config.threads).detector, g, {},
                                                               load_flow_predictor(dir + "/model"), {});
                            pipeline.set_overlap(config.overlap);
                            pipeline.set_deferred(config.deferred);
                            if (config.objects) pipeline.set_objects({});
                            for (const VelocitySample& v : velocities) pipeline.push_velocity(v);
                            EventBuffer block(1 << 16);
                            PipelineOutput out;
                            std::uint64_t labels = 0;
                            while (const std::size_t n = reader->read(block)) {
                              out.clear();
                              if (config.objects) pipeline.process(EventSpan(block.data(), n), out);
                              else pipeline.process(EventSpan(block.data(), n), out.flow);
                              labels += out.flow.size();
                            }
                            out.clear();
                            if (config.objects) pipeline.finish(out);
                            else pipeline.finish(out.flow);
                            labelled_counts[c] = labels + out.flow.size();
                            return pipeline.statistics().events;
                          }, "pipeline", c == 0});
  }
  const auto results = run_interleaved(candidates, rounds);
  std::printf("pipeline end to end, M events/s (median of %d rounds, %u cores; ratios to the sequential one-thread pipeline)\n", rounds, cores);
  print_results(results, "M ev/s");
  for (std::size_t c = 1; c < configurations.size(); ++c)
    if (labelled_counts[c] != labelled_counts[0]) {
      std::fprintf(stderr, "bench_pipeline: %s labelled %llu events, the sequential pipeline %llu\n", configurations[c].name.c_str(),
                   static_cast<unsigned long long>(labelled_counts[c]), static_cast<unsigned long long>(labelled_counts[0]));
      return 1;
    }
  std::printf("every configuration labelled the same %llu flow events\n", static_cast<unsigned long long>(labelled_counts[0]));
  const double without = results[results.size() - 2].mitems_per_s, with = results.back().mitems_per_s;
  std::printf("the object stage's share of imd run's time: %.1f %% (1 - %.2f / %.2f M ev/s)\n", 100 * (1 - with / without), with, without);
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "pipeline"}, {"cores", cores}, {"rounds", rounds},
                                               {"results", to_json(results)}, {"object_stage_share", 1 - with / without}}.dump(2);
  std::filesystem::remove_all(dir);
  return 0;
}
