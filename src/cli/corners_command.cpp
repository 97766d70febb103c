// imd corners IN: the corner stage on a recording, with the CPU reference or the Vulkan backend.

#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/harris_options.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "cli/threads_option.hpp"
#include "corners/cpu_detector.hpp"
#include "corners/cpu_reference_detector.hpp"
#include "corner_backend.hpp"
#include "io/event_array_format.hpp"
#include "io/pixel_budget.hpp"
#include "vulkan_corner_detector.hpp"

namespace imd::cli {

namespace {

struct CornersArgs {
  std::string in, out, scores, backend = "auto";  // cpu: the fast path; reference: the specification
  std::size_t batch = 65536;
  unsigned threads = 1;
  std::size_t step = 0;  // the device's default
  HarrisArgs harris_args;
  ReadArgs read;
  bool json = false;
  bool quiet = false;
};

void run_corners(const CornersArgs& a) {
  const HarrisParameters harris = a.harris_args.resolved();
  auto stream = open_event_reader(a.in, a.read.to_options());
  const SensorGeometry g = stream->info().geometry;
  require_stage_pixels(a.in, g);
  std::unique_ptr<vk::VulkanContext> context;
  std::unique_ptr<CornerDetector> detector;
  std::string device = "cpu", backend = a.backend, reason = "asked for";
  std::size_t step = 0;
  unsigned threads = 1;
  if (backend == "auto") {
    const vk::BackendChoice choice = vk::choose_corner_backend();
    backend = choice.kind == vk::CornerBackendKind::vulkan ? "vulkan" : "cpu";
    reason = choice.reason;
  }
  if (backend == "vulkan") {
    context = std::make_unique<vk::VulkanContext>();
    detector = std::make_unique<vk::VulkanCornerDetector>(*context, g, harris, vk::VulkanCornerOptions{.batch_size = a.batch, .step_size = a.step});
    step = static_cast<vk::VulkanCornerDetector&>(*detector).step_size();
  } else if (backend == "reference") {
    detector = std::make_unique<CpuReferenceDetector>(g, harris);
  } else {
    CpuDetector cpu = make_cpu_detector(g, harris, a.threads);
    detector = std::move(cpu.detector);
    device = "cpu (" + cpu.path + ")";
    threads = cpu.threads;
  }
  auto writer = open_event_writer(a.out, g);
  std::unique_ptr<EventArrayWriter<std::int64_t>> scores;
  if (!a.scores.empty()) scores = std::make_unique<EventArrayWriter<std::int64_t>>(a.scores);
  Progress progress("corners", a.quiet || a.json);
  EventBuffer block(std::max<std::size_t>(a.batch, 1 << 16));
  std::vector<CornerEvent> out;
  EventBuffer corners;
  std::vector<std::int64_t> block_scores;
  std::uint64_t events = 0, corner_count = 0;
  double compute_s = 0;
  while (const std::size_t n = stream->read(block)) {
    out.clear();
    const Stopwatch compute;
    detector->process(EventSpan(block.data(), n), out);
    compute_s += compute.seconds();
    corners.clear();
    block_scores.clear();
    for (const CornerEvent& c : out) {
      if (c.corner) corners.push_back(c.event);
      block_scores.push_back(c.score);
    }
    writer->write(corners);
    if (scores) scores->write(block_scores);
    events += n;
    corner_count += corners.size();
    progress.update(events, stream->fraction_done());
  }
  writer->commit();
  if (scores) scores->commit();
  progress.finish();
  const nlohmann::json j = {{"in", a.in},
                            {"out", a.out},
                            {"backend", backend},
                            {"device", context ? context->description().name : device},
                            {"threads", threads},
                            {"backend_reason", reason},
                            {"batch", backend == "vulkan" ? a.batch : 0},
                            {"step", step},
                            {"radius", harris.radius},
                            {"window_events", harris.window_events},
                            {"threshold", harris.threshold},
                            {"events", events},
                            {"corners", corner_count},
                            {"seconds", compute_s},
                            {"mev_per_s", compute_s > 0 ? static_cast<double>(events) / compute_s / 1e6 : 0.0}};
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  else if (!a.quiet)
    std::fprintf(stderr, "imd corners: %llu of %llu events are corners (%s on %s, %u thread%s; %s; %.2f M ev/s)\n",
                 static_cast<unsigned long long>(corner_count), static_cast<unsigned long long>(events), backend.c_str(),
                 j["device"].get<std::string>().c_str(), threads, threads > 1 ? "s" : "", reason.c_str(), j["mev_per_s"].get<double>());
}

}  // namespace

void add_corners_command(CLI::App& app) {
  auto args = std::make_shared<CornersArgs>();
  CLI::App* sub = app.add_subcommand("corners", "event-based Harris corners on local surfaces (exact integer scores)");
  sub->add_option("IN", args->in, "input event file or ROS bag")->required()->check(CLI::ExistingPath);
  sub->add_option("--out", args->out, "the corner events, as an event file (format from the extension)")->required();
  sub->add_option("--scores", args->scores, "also write every event's score, aligned with the input (per-event array)");
  sub->add_option("--backend", args->backend,
                  "auto (default: Vulkan on a GPU, else the CPU path; lavapipe is no GPU), cpu (the fastest exact CPU path: AVX-512 "
                  "where the CPU has it, on --threads), reference (the specification, slow) or vulkan; all give the same scores")
      ->check(CLI::IsMember({"auto", "cpu", "reference", "vulkan"}));
  add_threads_option(*sub, args->threads);
  sub->add_option("--batch", args->batch, "events per Vulkan batch (a transport unit: results do not depend on it)")
      ->check(integer_within(1, 65535 * 64));
  sub->add_option("--step", args->step,
                  "events per surface update on the Vulkan device (results do not depend on it); default: 2048 on a CPU "
                  "device such as lavapipe (at most 32768 there), the whole batch on a GPU")
      ->check(integer_within(1, 65535 * 64));
  add_harris_options(*sub, args->harris_args);
  add_read_options(*sub, args->read);
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_corners(*args); });
}

}  // namespace imd::cli
