// Corner-stage throughput in M events/s: the CPU reference and the Vulkan backend at several
// batch sizes, on a simulated test preset and on a real UZH slice, interleaved round by round,
// each with its ratio to the CPU reference of the same run. Transfers are included: a Vulkan
// run is process() from host events to host scores; detectors are made before the timing.
//
// The CPU path in strips runs on 1, 2, 4 ... threads up to all cores; its scaling is reported as
// the ratio to the one-thread path of the same run, twice: with the workers woken by an untimed
// packet just before each timed one (a stream's steady state: its workers never sleep long), and
// from idle (the timed packet wakes them, after the one-thread candidates left the other cores
// idle for a second; on a virtual machine that wake can take a fraction of a millisecond).
//
//   build/bin/bench_corners [--data DIR] [--seconds S] [--rounds R] [--cpu-only] [--json FILE]

#include <filesystem>
#include <fstream>
#include <optional>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "corners/cpu_reference_detector.hpp"
#include "corners/cpu_detector.hpp"
#include "corners/strip_threaded_detector.hpp"
#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/simulator.hpp"
#include "vulkan_corner_detector.hpp"

int main(int argc, char** argv) {
  using namespace imd;
  using namespace imd::bench;
  CLI::App app{"corner-stage throughput: CPU reference and Vulkan batches"};
  std::string data, json_path, dir = "/tmp/imd-bench-corners";
  double seconds = 0.3;
  int rounds = 3;
  app.add_option("--data", data, "IMD_DATA_DIR, to add a real UZH slice");
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  bool cpu_only = false;
  app.add_flag("--cpu-only", cpu_only, "leave out the Vulkan backend");
  CLI11_PARSE(app, argc, argv);

  struct Input {
    std::string name;
    SensorGeometry geometry;
    EventBuffer events;
  };
  std::vector<Input> inputs;
  {
    sim::SimulationConfig c = sim::preset_config("test-hand-130");
    c.duration_s = seconds;
    sim::simulate(c, dir);
    NativeReader r(RecordingPaths{dir}.events());
    Input in{"sim test-hand-130", r.info().geometry, {}};
    EventBuffer block(1 << 16);
    while (const std::size_t n = r.read(block)) in.events.insert(in.events.end(), block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
    inputs.push_back(std::move(in));
    std::filesystem::remove_all(dir);
  }
  if (!data.empty()) {
    auto r = open_event_reader(data + "/uzh_event_camera_dataset/shapes_rotation/events.txt");
    Input in{"uzh shapes_rotation", r->info().geometry, {}};
    EventBuffer block(1 << 16);
    while (const std::size_t n = r->read(block)) in.events.insert(in.events.end(), block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
    inputs.push_back(std::move(in));
  }
  std::optional<vk::VulkanContext> context;
  if (!cpu_only) context.emplace();
  const std::string device = context ? context->description().name : "none (--cpu-only)";
  const HarrisParameters p;
  // Detectors are made once (pipelines, buffers), outside the timing; each run feeds the whole
  // input again, onto the surface the previous run left, which costs the same as a fresh one.
  std::vector<std::unique_ptr<CornerDetector>> detectors;
  std::vector<Candidate> candidates;
  const auto strips_name = [&](unsigned threads, bool from_idle) {
    return "cpu " + cpu_path(p) + " strips, " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "") + (from_idle ? ", from idle" : "");
  };
  const auto add = [&](const Input& in, const std::string& name, std::unique_ptr<CornerDetector> detector, bool baseline,
                       bool wake_first = false) {
    CornerDetector* d = detector.get();
    detectors.push_back(std::move(detector));
    const Input* input = &in;
    candidates.push_back({in.name + ": " + name, [d, input] {
                            std::vector<CornerEvent> out;
                            out.reserve(input->events.size());
                            d->process(input->events, out);
                            return static_cast<std::uint64_t>(out.size());
                          }, in.name, baseline});
    // A packet large enough for the workers (8192 events; the surface takes them as the run's would).
    if (wake_first)
      candidates.back().prepare = [d, input] {
        std::vector<CornerEvent> out;
        d->process(EventSpan(input->events).first(std::min<std::size_t>(input->events.size(), 8192)), out);
      };
  };
  for (const Input& in : inputs) {
    add(in, "cpu reference", std::make_unique<CpuReferenceDetector>(in.geometry, p), true);
    add(in, "cpu portable", std::make_unique<CpuFastDetector>(in.geometry, p), false);
    if (CpuAvx512Detector::supported(p)) add(in, "cpu avx-512", std::make_unique<CpuAvx512Detector>(in.geometry, p), false);
    // The fastest path in strips: 1 thread (the strips' bookkeeping alone) and up to all cores.
    for (unsigned threads = 1; threads <= std::max(2u, all_cores()); threads *= 2) {
      if (threads > 1) add(in, strips_name(threads, true), std::make_unique<StripThreadedDetector>(in.geometry, p, threads), false);
      add(in, strips_name(threads, false), std::make_unique<StripThreadedDetector>(in.geometry, p, threads), false, threads > 1);
    }
    if (!context) continue;
    for (const std::size_t batch : {std::size_t{4096}, std::size_t{16384}, std::size_t{65536}, std::size_t{262144}})
      add(in, "vulkan batch " + std::to_string(batch), std::make_unique<vk::VulkanCornerDetector>(*context, in.geometry, p, vk::VulkanCornerOptions{.batch_size = batch}), false);
    // The step (events per surface update on the device) at one batch size.
    for (const std::size_t step : {std::size_t{512}, std::size_t{1024}, std::size_t{4096}, std::size_t{65536}})
      add(in, "vulkan batch 65536 step " + std::to_string(step),
          std::make_unique<vk::VulkanCornerDetector>(*context, in.geometry, p, vk::VulkanCornerOptions{.step_size = step}), false);
    // Floors at batch 65536 with the default step (their outputs are not scores): the host's
    // work, transfers and dispatches alone; and that plus reading each event's window.
    for (const auto& [work, name] : {std::pair{vk::ShaderWork::none, "no per-event work"}, std::pair{vk::ShaderWork::window, "window ages only"}})
      add(in, std::string("vulkan floor, ") + name,
          std::make_unique<vk::VulkanCornerDetector>(*context, in.geometry, p, vk::VulkanCornerOptions{.work = work}), false);
  }
  const auto results = run_interleaved(candidates, rounds);
  std::printf("corner stage, M events/s (median of %d rounds; device %s; Vulkan includes transfers)\n", rounds, device.c_str());
  print_results(results, "M ev/s");
  // Strips against the one-thread path of the same input and run.
  nlohmann::json scaling = nlohmann::json::array();
  std::printf("\nthreads: strips against the one-thread %s path of the same run (%u cores)\n", cpu_path(p).c_str(), all_cores());
  for (const Input& in : inputs) {
    const auto rate = [&](const std::string& name) {
      for (const Result& r : results)
        if (r.name == in.name + ": " + name) return r.mitems_per_s;
      return 0.0;
    };
    const double one = rate("cpu " + cpu_path(p));
    for (unsigned threads = 1; threads <= std::max(2u, all_cores()); threads *= 2) {
      const double ratio = rate(strips_name(threads, false)) / one;
      nlohmann::json row = {{"input", in.name}, {"threads", threads}, {"ratio_to_one_thread", ratio}};
      std::printf("  %-24s %2u thread%s %6.2fx", in.name.c_str(), threads, threads > 1 ? "s" : " ", ratio);
      if (threads > 1) {
        const double from_idle = rate(strips_name(threads, true)) / one;
        std::printf("   from idle %6.2fx", from_idle);
        row["ratio_to_one_thread_from_idle"] = from_idle;
      }
      std::printf("\n");
      scaling.push_back(row);
    }
  }
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "corners"}, {"device", device}, {"cores", all_cores()}, {"rounds", rounds},
                                               {"results", to_json(results)}, {"thread_scaling", scaling}}.dump(2);
  return 0;
}
