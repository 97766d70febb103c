// imd simulate: a recording folder from the built-in simulator.

#include <cstdio>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "cli/option_values.hpp"
#include "cli/progress.hpp"
#include "cli/time_offset_option.hpp"
#include "io/binary_input.hpp"
#include "io/event_files.hpp"
#include "io/output_folder.hpp"
#include "sim/simulator.hpp"

namespace imd::cli {

namespace {

struct SimulateArgs {
  std::string preset, config, out, geometry, log_offset;
  std::uint64_t seed = 1;
  double duration_s = 0;
  bool json = false;
  bool quiet = false;
};

void run_simulate(const SimulateArgs& a) {
  OutputFolder folder(a.out, "meta.json");
  sim::SimulationConfig config = a.preset.empty() ? sim::SimulationConfig{} : sim::preset_config(a.preset);
  if (!a.config.empty()) {
    require_regular_file(a.config);  // a FIFO would block the open
    std::ifstream in(a.config);
    if (!in) throw std::runtime_error(a.config + ": cannot open");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
      throw std::runtime_error(a.config + ": " + e.what());
    }
    if (j.contains("preset") && a.preset.empty()) config = sim::preset_config(j["preset"].get<std::string>());
    try {
      config = sim::apply_json(config, j);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(a.config + ": " + e.what());
    }
  }
  config.seed = a.seed;
  if (!a.geometry.empty()) {
    const SensorGeometry g = parse_geometry(a.geometry);
    config = sim::resized(config, static_cast<int>(g.width), static_cast<int>(g.height));
  }
  if (a.duration_s > 0) config.duration_s = a.duration_s;
  if (!a.log_offset.empty()) config.log_offset_us = parse_time_offset_us(a.log_offset);
  Progress progress("simulate", a.quiet || a.json);
  const auto summary = sim::simulate(config, folder.path(), [&](double t, std::uint64_t events) {
    progress.update(events, t / config.duration_s);
  });
  folder.commit();
  progress.finish();
  const nlohmann::json j = {{"out", a.out},
                            {"preset", config.preset},
                            {"seed", config.seed},
                            {"events", summary.events},
                            {"object_events", summary.object_events},
                            {"noise_events", summary.noise_events},
                            {"frames", summary.frames},
                            {"duration_s", summary.duration_s},
                            {"seconds", summary.wall_s},
                            {"simulated_s_per_s", summary.duration_s / summary.wall_s},
                            {"mev_per_s", static_cast<double>(summary.events) / summary.duration_s / 1e6}};
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  else if (!a.quiet)
    std::fprintf(stderr, "imd simulate: %s: %llu events in %.1f s (%.2f M ev/s), %.2f simulated s per s\n", a.out.c_str(),
                 static_cast<unsigned long long>(summary.events), summary.duration_s,
                 static_cast<double>(summary.events) / summary.duration_s / 1e6, summary.duration_s / summary.wall_s);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  std::string presets;
  for (const auto& n : sim::preset_names()) presets += (presets.empty() ? "" : ", ") + n;
  CLI::App* sub = app.add_subcommand("simulate", "simulate a robot head (or a hand-held camera with a gyroscope) looking at a room "
                                                 "while objects move; writes a recording folder with per-event ground truth");
  sub->add_option("--preset", args->preset, "a built-in recording (docs/simulator.md): " + presets);
  sub->add_option("--config", args->config, "JSON file of parameters (see meta.json of any recording for every key)");
  sub->add_option("--seed", args->seed, "random seed: the same seed gives the same bytes")
      ->check(integer_within(0, 18446744073709551615.0));
  sub->add_option("--geometry", args->geometry, "sensor size WIDTHxHEIGHT: the same view at other pixels (field of view kept, "
                  "speeds and rectangles in pixels scaled; default the preset's: 304x240, the iCub's ATIS, or the hd presets')");
  sub->add_option("--duration", args->duration_s, "simulated seconds (overrides the preset)")->check(number_within(0.001, 86400, "s"));
  sub->add_option("--log-offset", args->log_offset,
                  "write joints.txt or imu.txt on a clock this far behind the events' (log time + this = event time: what imd align "
                  "finds and --time-offset undoes), e.g. --log-offset=-37ms; a bare number is us (default 0)")
      ->check(time_offset_check());
  sub->add_option("--out", args->out, "recording folder to write")->required();
  sub->add_flag("--json", args->json, "print a JSON summary");
  sub->add_flag("--quiet", args->quiet, "no progress display");
  sub->callback([args] { run_simulate(*args); });
}

}  // namespace imd::cli
