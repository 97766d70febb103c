// imd track IN: corner events → flow events. IN is a corner-event file (what imd corners
// writes) or a recording folder, whose events go through the corner stage first; a simulated
// recording's true velocities then score the flow.

#include <cstdio>
#include <filesystem>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/harris_options.hpp"
#include "cli/progress.hpp"
#include "cli/threads_option.hpp"
#include "cli/read_options.hpp"
#include "cli/tracker_options.hpp"
#include "corners/cpu_detector.hpp"
#include "eval/flow_quality.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/event_array_format.hpp"
#include "io/event_files.hpp"
#include "io/pixel_budget.hpp"
#include "io/recording.hpp"
#include "pipeline/source_events.hpp"
#include "tracking/corner_tracker.hpp"

namespace imd::cli {

namespace {

struct TrackArgs {
  std::string in, out;
  HarrisArgs harris;
  unsigned threads = 1;
  TrackerArgs tracker;
  ReadArgs read;
  bool json = false, quiet = false;
};

void run_track(const TrackArgs& a) {
  const bool recording = std::filesystem::is_directory(a.in) && !detect_bag_format(a.in);
  const RecordingPaths paths{a.in};
  auto stream = open_event_reader(recording ? paths.events() : a.in, a.read.to_options());
  const SensorGeometry g = stream->info().geometry;
  require_stage_pixels(recording ? paths.events() : a.in, g);
  CpuDetector corners;
  if (recording) corners = make_cpu_detector(g, a.harris.resolved(), a.threads);
  // Truth, where the recording has it.
  std::unique_ptr<EventArrayReader<EventLabel>> labels;
  std::unique_ptr<EventArrayReader<ImageVelocity>> velocities;
  if (recording && std::filesystem::exists(paths.labels()) && std::filesystem::exists(paths.velocity())) {
    labels = std::make_unique<EventArrayReader<EventLabel>>(paths.labels());
    velocities = std::make_unique<EventArrayReader<ImageVelocity>>(paths.velocity());
  }
  CornerTracker tracker(g, a.tracker.resolved(a.harris.paper()));
  FlowQualityMeter quality;
  EventArrayWriter<FlowEvent> writer(a.out);
  Progress progress("track", a.quiet || a.json);
  EventBuffer block(1 << 16);
  std::vector<CornerEvent> corner_events;
  std::vector<FlowEvent> flow;
  std::vector<EventLabel> block_labels(block.size());
  std::vector<ImageVelocity> block_velocities(block.size());
  std::uint64_t events = 0;
  double corner_s = 0, track_s = 0;
  while (const std::size_t n = stream->read(block)) {
    corner_events.clear();
    flow.clear();
    const Stopwatch corner_time;
    if (recording) {
      corners.detector->process(EventSpan(block.data(), n), corner_events);
    } else {
      for (std::size_t i = 0; i < n; ++i) corner_events.push_back({block[i], 0, true});
    }
    corner_s += corner_time.seconds();
    const Stopwatch track_time;
    tracker.process(corner_events, flow);
    track_s += track_time.seconds();
    if (labels) {
      if (labels->read(std::span(block_labels).first(n)) != n || velocities->read(std::span(block_velocities).first(n)) != n)
        throw std::runtime_error(a.in + ": labels or velocities end before the events");
      for_each_source(std::span<const CornerEvent>(corner_events), std::span<const FlowEvent>(flow),
                      [](const FlowEvent& f) { return f.event; },
                      [&](std::size_t i, const FlowEvent& f) { quality.add({f.vx, f.vy}, block_velocities[i], block_labels[i]); });
    }
    writer.write(flow);
    events += n;
    progress.update(events, stream->fraction_done());
  }
  writer.commit();
  progress.finish();
  const auto& s = tracker.statistics();
  nlohmann::json j = {{"in", a.in},
                      {"out", a.out},
                      {"events", events},
                      {"corner_events", s.corner_events},
                      {"flow_events", s.flow_events},
                      {"clusters_created", s.clusters_created},
                      {"mean_active_clusters", s.corner_events ? s.active_sum / static_cast<double>(s.corner_events) : 0.0},
                      {"corner_seconds", corner_s},
                      {"track_seconds", track_s},
                      {"track_mev_per_s", track_s > 0 ? static_cast<double>(s.corner_events) / track_s / 1e6 : 0.0}};
  if (labels) {
    const FlowQuality q = quality.result();
    j["truth"] = {{"background_flow_events", q.background},
                  {"object_flow_events", q.object},
                  {"background_median_relative_error", q.background_median_error},
                  {"background_p90_relative_error", q.background_p90_error},
                  {"object_median_relative_error", q.object_median_error},
                  {"object_p90_relative_error", q.object_p90_error}};
  }
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!a.quiet) {
    std::fprintf(stderr, "imd track: %llu corner events → %llu flow events, %llu clusters (%.1f active on average)\n",
                 static_cast<unsigned long long>(s.corner_events), static_cast<unsigned long long>(s.flow_events),
                 static_cast<unsigned long long>(s.clusters_created), j["mean_active_clusters"].get<double>());
    if (labels)
      std::fprintf(stderr, "  median relative velocity error: background %.1f %%, object %.1f %%\n",
                   100 * j["truth"]["background_median_relative_error"].get<double>(),
                   100 * j["truth"]["object_median_relative_error"].get<double>());
  }
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* sub = app.add_subcommand("track", "cluster corner events and give them line-fit velocities (flow events)");
  sub->add_option("IN", args->in, "a corner-event file (from imd corners), or a recording folder (corners are found first)")
      ->required()
      ->check(CLI::ExistingPath);
  sub->add_option("--out", args->out, "the flow events (a per-event array of flow events, .imdflow)")->required();
  add_tracker_options(*sub, args->tracker);
  add_harris_options(*sub, args->harris);
  add_threads_option(*sub, args->threads);
  add_read_options(*sub, args->read);
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_track(*args); });
}

}  // namespace imd::cli
