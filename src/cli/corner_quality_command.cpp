// imd corner-quality REC: the corner stage on a simulated recording, scored against the scene's
// true corners (which the recording's meta.json lets the simulator rebuild).

#include <cstdio>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/harris_options.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/threads_option.hpp"
#include "corners/cpu_detector.hpp"
#include "eval/corner_quality.hpp"
#include "io/native_format.hpp"
#include "io/recording.hpp"
#include "sim/true_corners.hpp"

namespace imd::cli {

namespace {

struct CornerQualityArgs {
  std::string recording;
  HarrisArgs harris;
  unsigned threads = 1;
  double radius_px = 2;
  double frame_ms = 1;
  double min_visible_ms = 20;
  bool json = false, quiet = false;
};

void run_corner_quality(const CornerQualityArgs& a) {
  const HarrisParameters harris = a.harris.resolved();
  const RecordingPaths paths{a.recording};
  const sim::SimulationConfig config = sim::recording_config(paths.meta());
  const sim::World world(config);
  // Regions an event pixel tells apart: a step of its contrast threshold.
  const std::vector<sim::SceneCorner> corners = sim::scene_corners(world.scene(), config.pixels.contrast_on);
  NativeReader reader(paths.events());
  const SensorGeometry g = reader.info().geometry;
  CpuDetector cpu = make_cpu_detector(g, harris, a.threads);
  const auto frame_us = static_cast<std::int64_t>(a.frame_ms * 1000);
  CornerQualityMeter meter(g, a.radius_px, std::max(1, static_cast<int>(10.0 / a.frame_ms)));
  Progress progress("corner quality", a.quiet || a.json);
  EventBuffer block(1 << 16);
  std::vector<CornerEvent> out, pending;
  std::int64_t frame = 0;  // events nearest to frame k's time k·frame_us are pending
  const auto flush_until = [&](std::int64_t next_frame) {
    for (; frame < next_frame; ++frame) {
      meter.add_frame(sim::visible_corners(world, corners, static_cast<double>(frame * frame_us) / 1e6), pending);
      pending.clear();
    }
  };
  std::uint64_t events = 0;
  while (const std::size_t n = reader.read(block)) {
    out.clear();
    cpu.detector->process(EventSpan(block.data(), n), out);
    for (const CornerEvent& e : out) {
      flush_until((e.event.t + frame_us / 2) / frame_us);
      pending.push_back(e);
    }
    events += n;
    progress.update(events, reader.fraction_done());
  }
  flush_until(frame + 1);
  progress.finish();
  const CornerQuality q = meter.result(static_cast<int>(a.min_visible_ms / a.frame_ms));
  const nlohmann::json j = {{"recording", a.recording},
                            {"radius", harris.radius},
                            {"window_events", harris.window_events},
                            {"threshold", harris.threshold},
                            {"near_px", a.radius_px},
                            {"scene_corners", corners.size()},
                            {"events", q.events},
                            {"corner_events", q.corner_events},
                            {"corner_events_near", q.corner_events_near},
                            {"events_near", q.events_near},
                            {"tracks", q.tracks},
                            {"tracks_detected", q.tracks_detected},
                            {"windows_detected", q.windows_detected}};
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%llu corner events of %llu: %.1f %% within %.1f px of a true corner (all events: %.1f %%)\n",
                static_cast<unsigned long long>(q.corner_events), static_cast<unsigned long long>(q.events),
                100 * q.corner_events_near, a.radius_px, 100 * q.events_near);
    std::printf("true corner tracks with corner events: %.1f %% of %llu; 10 ms windows: %.1f %%\n", 100 * q.tracks_detected,
                static_cast<unsigned long long>(q.tracks), 100 * q.windows_detected);
  }
}

}  // namespace

void add_corner_quality_command(CLI::App& app) {
  auto args = std::make_shared<CornerQualityArgs>();
  CLI::App* sub = app.add_subcommand("corner-quality", "score the corner stage against a simulated recording's true corners");
  sub->add_option("REC", args->recording, "a recording folder made by imd simulate")->required()->check(CLI::ExistingDirectory);
  add_harris_options(*sub, args->harris);
  add_threads_option(*sub, args->threads);
  sub->add_option("--near", args->radius_px, "how near a true corner counts, px")->check(number_within(0.1, 100, "px"));
  sub->add_option("--frame-ms", args->frame_ms, "time step of the true corners")->check(number_within(0.1, 10, "ms"));
  sub->add_option("--min-visible-ms", args->min_visible_ms, "shortest visible life of a counted track")->check(number_within(0, 1e6, "ms"));
  sub->add_flag("--json", args->json, "print the result as JSON");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_corner_quality(*args); });
}

}  // namespace imd::cli
