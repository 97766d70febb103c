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
// Beside the simulated packet and the UZH slices (every slice of the folder), a synthetic stream:
// --stream-seconds of the simulator's test-hand-130 (the head pans and tilts while a hand turns a
// box, 304x240, about 3 M events), fed in one call, and in blocks of 65,536 events as `imd
// corners` reads a file, so that the strips must follow the events across the sensor. Only the
// one-thread path and the strips run on it (the reference would take minutes).
//
// --wait-quiet starts each timed run once other processes have left the cores idle (a shared
// machine's builds come and go), and counts the runs that started busy after 3 s of waiting.
//
// --strips-only times the one-thread path and the strips alone.
//
//   build/bin/bench_corners [--data DIR] [--seconds S] [--stream-seconds S] [--rounds R] [--cpu-only] [--strips-only]
//       [--wait-quiet] [--json FILE]

#include <algorithm>
#include <filesystem>
#include <memory>
#include <fstream>
#include <optional>
#include <thread>
#include <chrono>

#include <CLI/CLI.hpp>

#include "bench_harness.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "corners/cpu_reference_detector.hpp"
#include "corners/cpu_detector.hpp"
#include "corners/strip_threaded_detector.hpp"
#include "io/event_files.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/simulator.hpp"
#include "vulkan_corner_detector.hpp"

namespace {

using namespace imd;

struct Input {
  std::string name;
  SensorGeometry geometry;
  EventBuffer events;
  bool every_backend = true;   // the reference, the portable path and Vulkan too, or the fast paths only
  std::size_t block = 0;       // fed in blocks of this many events (0: one call)
};

template <typename Reader>
EventBuffer read_all(Reader& r) {
  EventBuffer events, block(1 << 16);
  while (const std::size_t n = r.read(block)) events.insert(events.end(), block.begin(), block.begin() + static_cast<std::ptrdiff_t>(n));
  return events;
}

// The cores' busy share over `window` from /proc/stat (this process idle meanwhile).
double busy_share(std::chrono::milliseconds window) {
  const auto sample = [] {
    std::ifstream stat("/proc/stat");
    std::string cpu;
    std::uint64_t user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    stat >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    return std::pair{user + nice + system + irq + softirq + steal, idle + iowait};
  };
  const auto [busy0, idle0] = sample();
  std::this_thread::sleep_for(window);
  const auto [busy1, idle1] = sample();
  const double total = static_cast<double>((busy1 - busy0) + (idle1 - idle0));
  return total > 0 ? static_cast<double>(busy1 - busy0) / total : 0;
}

// Waits, for at most `patience`, until other processes leave the cores idle (under 10 % busy
// over 200 ms); whether they did.
bool wait_for_quiet(std::chrono::seconds patience) {
  const auto until = std::chrono::steady_clock::now() + patience;
  while (std::chrono::steady_clock::now() < until)
    if (busy_share(std::chrono::milliseconds(200)) < 0.1) return true;
  return false;
}

Input simulated(const std::string& name, double seconds, const std::string& dir) {
  sim::SimulationConfig c = sim::preset_config("test-hand-130");
  c.duration_s = seconds;
  sim::simulate(c, dir);
  NativeReader r(RecordingPaths{dir}.events());
  Input in{name, r.info().geometry, read_all(r)};
  std::filesystem::remove_all(dir);
  return in;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace imd::bench;
  CLI::App app{"corner-stage throughput: CPU reference and Vulkan batches"};
  std::string data, json_path, dir = "/tmp/imd-bench-corners";
  double seconds = 0.3, stream_seconds = 7.4;
  int rounds = 3;
  app.add_option("--data", data, "IMD_DATA_DIR, to add the real UZH slices");
  app.add_option("--seconds", seconds, "simulated seconds of test-hand-130, in one packet")->check(CLI::PositiveNumber);
  app.add_option("--stream-seconds", stream_seconds, "simulated seconds of test-hand-130 for the synthetic stream (0: none)")->check(CLI::NonNegativeNumber);
  app.add_option("--rounds", rounds, "interleaved rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  bool cpu_only = false, strips_only = false, quiet = false;
  app.add_flag("--cpu-only", cpu_only, "leave out the Vulkan backend");
  app.add_flag("--strips-only", strips_only, "only the one-thread path and the strips (implies --cpu-only)");
  app.add_flag("--wait-quiet", quiet, "start each timed run once other processes leave the cores idle (at most 3 s)");
  CLI11_PARSE(app, argc, argv);
  cpu_only = cpu_only || strips_only;

  std::vector<Input> inputs;
  inputs.push_back(simulated("sim test-hand-130", seconds, dir));
  if (stream_seconds > 0) {
    Input stream = simulated("synthetic stream", stream_seconds, dir);
    stream.every_backend = false;
    Input blocks = stream;
    blocks.name += " in blocks";
    blocks.block = 65536;
    inputs.push_back(std::move(stream));
    inputs.push_back(std::move(blocks));
  }
  if (!data.empty()) {
    // Every slice of the folder, in name order; the reference and Vulkan on shapes_rotation only.
    std::vector<std::filesystem::path> slices;
    for (const auto& entry : std::filesystem::directory_iterator(data + "/uzh_event_camera_dataset"))
      if (std::filesystem::exists(entry.path() / "events.txt")) slices.push_back(entry.path());
    std::sort(slices.begin(), slices.end());
    for (const auto& slice : slices) {
      auto r = open_event_reader((slice / "events.txt").string());
      inputs.push_back({"uzh " + slice.filename().string(), r->info().geometry, read_all(*r), slice.filename() == "shapes_rotation"});
    }
  }
  std::optional<vk::VulkanContext> context;
  if (!cpu_only) context.emplace();
  const std::string device = context ? context->description().name : "none (--cpu-only)";
  const HarrisParameters p;
  // Detectors are made once (pipelines, buffers), outside the timing; each run feeds the whole
  // input again, onto the surface the previous run left, which costs the same as a fresh one.
  std::vector<std::unique_ptr<CornerDetector>> detectors;
  std::vector<Candidate> candidates;
  int noisy_runs = 0;  // timed runs started while other processes kept the cores busy
  const auto strips_name = [&](unsigned threads, bool from_idle) {
    return "cpu " + cpu_path(p) + " strips, " + std::to_string(threads) + " thread" + (threads > 1 ? "s" : "") + (from_idle ? ", from idle" : "");
  };
  const auto add = [&](const Input& in, const std::string& name, std::unique_ptr<CornerDetector> detector, bool baseline,
                       bool wake_first = false) {
    CornerDetector* d = detector.get();
    detectors.push_back(std::move(detector));
    const Input* input = &in;
    // Each run appends to the candidate's own output, cleared: its memory stays mapped from run
    // to run, as a stream's buffer does, so that no run pays the kernel's first touch of it.
    auto out = std::make_shared<std::vector<CornerEvent>>();
    candidates.push_back({in.name + ": " + name, [d, input, out] {
                            out->clear();
                            const EventSpan all(input->events);
                            const std::size_t block = input->block > 0 ? input->block : all.size();
                            for (std::size_t i = 0; i < all.size(); i += block) d->process(all.subspan(i, std::min(block, all.size() - i)), *out);
                            return static_cast<std::uint64_t>(out->size());
                          }, in.name, baseline});
    // A packet large enough for the workers (8192 events; the surface takes them as the run's would).
    candidates.back().prepare = [d, input, wake_first, quiet, &noisy_runs] {
      if (quiet && !wait_for_quiet(std::chrono::seconds(3))) ++noisy_runs;
      if (!wake_first) return;
      std::vector<CornerEvent> woken;
      d->process(EventSpan(input->events).first(std::min<std::size_t>(input->events.size(), 8192)), woken);
    };
  };
  for (const Input& in : inputs) {
    if (in.every_backend && !strips_only) {
      add(in, "cpu reference", std::make_unique<CpuReferenceDetector>(in.geometry, p), true);
      add(in, "cpu portable", std::make_unique<CpuFastDetector>(in.geometry, p), false);
    }
    add(in, "cpu " + cpu_path(p), make_one_thread_cpu_detector(in.geometry, p), !in.every_backend || strips_only);
    // The fastest path in strips: 1 thread (the strips' bookkeeping alone) and up to all cores.
    for (unsigned threads = 1; threads <= std::max(2u, all_cores()); threads *= 2) {
      if (threads > 1) add(in, strips_name(threads, true), std::make_unique<StripThreadedDetector>(in.geometry, p, threads), false);
      add(in, strips_name(threads, false), std::make_unique<StripThreadedDetector>(in.geometry, p, threads), false, threads > 1);
    }
    if (!context || !in.every_backend) continue;
    for (const std::size_t batch : {std::size_t{4096}, std::size_t{16384}, std::size_t{65536}, std::size_t{262144}})
      add(in, "vulkan batch " + std::to_string(batch), std::make_unique<vk::VulkanCornerDetector>(*context, in.geometry, p, vk::VulkanCornerOptions{.batch_size = batch}), false);
    // The step (events per surface update on the device) at one batch size.
    for (const std::size_t step : {std::size_t{512}, std::size_t{1024}, std::size_t{4096}, vk::kLongestCpuDeviceStep})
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
  if (quiet) std::printf("%d of %zu timed runs started with the cores still busy after 3 s\n", noisy_runs, candidates.size() * static_cast<std::size_t>(rounds));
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
      std::printf("  %-30s %2u thread%s %6.2fx", in.name.c_str(), threads, threads > 1 ? "s" : " ", ratio);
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
                                               {"waited_for_quiet", quiet}, {"runs_started_busy", noisy_runs},
                                               {"results", to_json(results)}, {"thread_scaling", scaling}}.dump(2);
  return 0;
}
