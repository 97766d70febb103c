// Tracking-stage throughput in M corner events/s: the tracker with the paper's parameters and
// with a FIFO time span and join window, against a copy of the same corner events into flow
// records (the memory floor), interleaved round by round. Corner events come from the corner
// stage on a simulated test preset and on a real UZH slice, made before the timing. Each run
// feeds the same tracker, its events shifted past t_refresh, so runs start from the state the
// last one left: a tracker in steady use.
//
//   build/bin/bench_tracking [--data DIR] [--seconds S] [--rounds R] [--json FILE]

#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "corners/cpu_detector.hpp"
#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/simulator.hpp"
#include "tracking/corner_tracker.hpp"

int main(int argc, char** argv) {
  using namespace imd;
  using namespace imd::bench;
  CLI::App app{"tracking-stage throughput"};
  std::string data, json_path, dir = "/tmp/imd-bench-tracking";
  double seconds = 2;
  int rounds = 5;
  app.add_option("--data", data, "IMD_DATA_DIR, to add a real UZH slice");
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::Range(1, 50));
  app.add_option("--json", json_path, "write the results as JSON here");
  CLI11_PARSE(app, argc, argv);

  struct Input {
    std::string name;
    SensorGeometry geometry;
    std::vector<CornerEvent> corners;
    std::int64_t span_us = 0;
  };
  const auto corner_events = [](const std::string& name, EventStream& r) {
    Input in{name, r.info().geometry, {}};
    CpuDetector d = make_cpu_detector(in.geometry, HarrisParameters{});
    EventBuffer block(1 << 16);
    std::vector<CornerEvent> out;
    while (const std::size_t n = r.read(block)) {
      out.clear();
      d.detector->process(EventSpan(block.data(), n), out);
      for (const CornerEvent& c : out)
        if (c.corner) in.corners.push_back(c);
    }
    in.span_us = in.corners.empty() ? 0 : in.corners.back().event.t - in.corners.front().event.t;
    return in;
  };
  std::vector<Input> inputs;
  {
    sim::SimulationConfig c = sim::preset_config("test-hand-130");
    c.duration_s = seconds;
    sim::simulate(c, dir);
    NativeReader r(RecordingPaths{dir}.events());
    inputs.push_back(corner_events("sim test-hand-130", r));
    std::filesystem::remove_all(dir);
  }
  if (!data.empty()) {
    auto r = open_event_reader(data + "/uzh_event_camera_dataset/shapes_rotation/events.txt");
    inputs.push_back(corner_events("uzh shapes_rotation", *r));
  }
  std::vector<Candidate> candidates;
  std::vector<std::unique_ptr<CornerTracker>> trackers;
  for (const Input& in : inputs) {
    const Input* input = &in;
    candidates.push_back({in.name + ": copy into flow records", [input] {
                            std::vector<FlowEvent> out(input->corners.size());
                            for (std::size_t i = 0; i < out.size(); ++i) out[i] = {input->corners[i].event, 0, 0, 0, 0};
                            return static_cast<std::uint64_t>(out.size());
                          }, in.name, true});
    const auto add = [&](const std::string& name, const TrackerParameters& p) {
      trackers.push_back(std::make_unique<CornerTracker>(in.geometry, p));
      CornerTracker* t = trackers.back().get();
      auto shift = std::make_shared<std::int64_t>(0);
      auto shifted = std::make_shared<std::vector<CornerEvent>>();
      candidates.push_back({in.name + ": " + name, [input, t, shift, shifted] {
                              // Shifting is a copy like the baseline's, so both pay for it.
                              shifted->resize(input->corners.size());
                              for (std::size_t i = 0; i < shifted->size(); ++i) {
                                (*shifted)[i] = input->corners[i];
                                (*shifted)[i].event.t += *shift;
                              }
                              *shift += input->span_us + 2'000'000;
                              std::vector<FlowEvent> out;
                              out.reserve(input->corners.size());
                              t->process(*shifted, out);
                              return static_cast<std::uint64_t>(input->corners.size());
                            }, in.name, false});
    };
    add("tracker, paper parameters", TrackerParameters::paper());
    add("tracker, imd defaults (predicted positions, 0.12 s fit span, outliers out, 12 px fit travel)", TrackerParameters{});
    add("tracker, imd defaults before the fit travel (0.2 s fit span)", TrackerParameters{.fit_span_s = 0.2, .fit_travel_px = 0});
    add("tracker, imd defaults without the agreement test", TrackerParameters{.fit_agreement = 0});
  }
  const auto results = run_interleaved(candidates, rounds);
  std::printf("tracking stage, M corner events/s (median of %d rounds, one core)\n", rounds);
  print_results(results, "M ev/s");
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "tracking"}, {"rounds", rounds}, {"results", to_json(results)}}.dump(2);
  return 0;
}
