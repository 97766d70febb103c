// imd align REC: the offset between the recording's motion log clock and its events' clock,
// from the data (the events' rate against the log's speed, egomotion/clock_offset_estimator.hpp);
// what --time-offset takes.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "cli/bag_topic_options.hpp"
#include "cli/commands.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/read_options.hpp"
#include "cli/reorder_window_option.hpp"
#include "egomotion/clock_offset_estimator.hpp"
#include "eval/gnuplot_figure.hpp"
#include "io/atomic_output.hpp"
#include "io/bag/bag_motion_logs.hpp"
#include "io/event_files.hpp"
#include "io/output_folder.hpp"
#include "io/proprioception_logs.hpp"
#include "pipeline/recording_velocities.hpp"

namespace imd::cli {

namespace {

struct AlignArgs {
  std::string recording, out, velocity = "auto";
  BagTopics topics;
  std::int64_t reorder_window_us = kDefaultReorderWindowUs;
  std::string search = "500ms", bin = "2ms", highpass = "0";
  bool json = false, quiet = false;
};

// The log's file name (or the bag's), for messages.
std::string log_name(const RecordingPaths& paths, const std::string& source) {
  if (const std::string bag = paths.motion_bag(); !bag.empty()) return std::filesystem::path(bag).filename().string();
  return std::filesystem::path(source == "encoders" ? paths.joints() : paths.imu()).filename().string();
}

// The encoder positions the source was chosen from, from the bag or joints.txt.
std::vector<JointSample> joint_positions(const RecordingPaths& paths) {
  if (const std::string bag = paths.motion_bag(); !bag.empty()) return read_bag_joints(bag, paths.topics.joints);
  return read_joint_log(paths.joints());
}

void write_outputs(const ClockOffset& r, const nlohmann::json& j, const std::string& out) {
  OutputFolder folder(out, "align.json");
  const std::string& dir = folder.path();
  write_file_atomically(dir + "/align.json", j.dump(2) + "\n");
  std::string csv = "offset_ms,correlation\n";
  for (std::size_t i = 0; i < r.lags_us.size(); ++i) {
    if (std::isnan(r.correlation[i])) continue;
    char line[64];
    std::snprintf(line, sizeof line, "%.3f,%.6f\n", r.lags_us[i] / 1000, r.correlation[i]);
    csv += line;
  }
  write_file_atomically(dir + "/correlation.csv", csv);
  char title[160];
  std::snprintf(title, sizeof title, "event rate against the speed of the log: offset %.2f ± %.2f ms", r.offset_us / 1000, r.uncertainty_us / 1000);
  char marker[96];
  std::snprintf(marker, sizeof marker, "set arrow from %.4f, graph 0 to %.4f, graph 1 nohead lc rgb '#d02020' dt 2\n", r.offset_us / 1000,
                r.offset_us / 1000);
  render_gnuplot_png(std::string("set terminal pngcairo size 800,500 font 'sans,11'\nset output out\nset datafile separator ','\nset grid\n") +
                         "set title '" + title + "'\nset xlabel 'offset: log time + offset = event time (ms)'\n"
                         "set ylabel 'correlation'\nset key off\n" +
                         (r.refusal.empty() ? marker : "") + "plot '" + dir + "/correlation.csv' every ::1 using 1:2 with lines lw 2 lc rgb '#3060c0'\n",
                     dir + "/correlation.png");
  folder.commit();
}

void run_align(const AlignArgs& a) {
  ClockOffsetOptions options;
  options.search_us = parse_duration_us(a.search);
  options.bin_us = parse_duration_us(a.bin);
  options.highpass_us = parse_duration_us(a.highpass);
  ClockOffsetEstimator estimator(options);
  const RecordingPaths paths{a.recording, a.topics, a.reorder_window_us};
  // The source chosen (and its file checked) as train and run choose it; encoder positions
  // differentiated without lag, though, since a lag would read as clock offset.
  RecordingVelocities log = recording_velocities(paths, parse_velocity_source(a.velocity), AdaptiveWindowParameters{});
  if (log.source == "encoders") log.samples = central_difference_velocities(joint_positions(paths));
  std::unique_ptr<EventStream> events = open_recording_events(paths);
  Progress progress("align", a.quiet || a.json);
  EventBuffer block(1 << 16);
  std::uint64_t seen = 0;
  while (const std::size_t n = events->read(block)) {
    estimator.add_events(EventSpan(block.data(), n));
    seen += n;
    progress.update(seen, events->fraction_done());
  }
  progress.finish();
  const ClockOffset r = estimator.estimate(log.samples);
  const std::string file = log_name(paths, log.source);
  nlohmann::json j = {{"recording", a.recording},
                      {"velocity_source", log.source},
                      {"log", file},
                      {"offset_us", r.offset_us},
                      {"uncertainty_us", r.uncertainty_us},
                      {"peak_correlation", r.peak_correlation},
                      {"second_peak", r.second_peak},
                      {"searched_us", r.searched_us},
                      {"bin_us", options.bin_us},
                      {"highpass_us", options.highpass_us},
                      {"block_offsets_us", r.block_offsets_us},
                      {"log_speed_variation", r.log_speed_variation},
                      {"events", r.events},
                      {"refusal", r.refusal}};
  if (!a.out.empty()) {
    write_outputs(r, j, a.out);
    j["figure"] = a.out + "/correlation.png";
  }
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  if (!r.refusal.empty()) throw std::runtime_error(a.recording + ": " + file + ": " + r.refusal);
  if (!a.json && !a.quiet) {
    char offset[32];
    std::snprintf(offset, sizeof offset, "%.2fms", r.offset_us / 1000);
    std::fprintf(stderr, "imd align: %s (%s) + %.2f ± %.2f ms = the events' clock (correlation %.2f; next peak %.2f; searched ±%.0f ms)\n",
                 file.c_str(), log.source.c_str(), r.offset_us / 1000, r.uncertainty_us / 1000, r.peak_correlation, r.second_peak,
                 r.searched_us / 1000);
    std::fprintf(stderr, "  use it: imd train ... --time-offset=%s, imd run %s ... --time-offset=%s\n", offset, a.recording.c_str(), offset);
    if (!a.out.empty()) std::fprintf(stderr, "  wrote %s/align.json, correlation.csv and correlation.png\n", a.out.c_str());
  }
  if (a.quiet && !a.json) std::printf("%.3f\n", r.offset_us / 1000);
}

}  // namespace

void add_align_command(CLI::App& app) {
  auto args = std::make_shared<AlignArgs>();
  CLI::App* sub = app.add_subcommand("align", "find the offset between a recording's motion log clock and its events' clock (what "
                                              "--time-offset takes), from the events' rate against the log's speed");
  sub->add_option("REC", args->recording, "a recording: a folder of events plus joints.txt or imu.txt, or a ROS bag with events and sensor_msgs/JointState or Imu")
      ->required()
      ->check(CLI::ExistingPath);
  add_bag_topic_options(*sub, args->topics);
  add_reorder_window_option(*sub, args->reorder_window_us);
  add_duration_option(*sub, "--search", args->search, "offsets tried: within ± this (default 500ms)", 1000, 3600LL * 1000000);
  // At least 100 us: the curves span the whole recording, a bin each.
  add_duration_option(*sub, "--bin", args->bin, "the curves' time step (default 2ms)", 100, 100000);
  add_duration_option(*sub, "--highpass", args->highpass,
                      "a moving average this long taken from the rate and the log's speed first (default 0: none; e.g. 100ms for a "
                      "recording whose speed drifts the whole way)",
                      0, 3600LL * 1000000);
  sub->add_option("--velocity", args->velocity, "the log: auto (joints.txt if present), encoders or gyro")
      ->check(CLI::IsMember({"auto", "encoders", "gyro"}));
  sub->add_option("--out", args->out, "folder for align.json, correlation.csv and correlation.png (the correlation against the offset)");
  sub->add_flag("--json", args->json, "print the result as JSON");
  sub->add_flag("--quiet", args->quiet, "no progress display; print only the offset in ms");
  sub->callback([args] { run_align(*args); });
}

}  // namespace imd::cli
