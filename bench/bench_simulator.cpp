// Simulation speed: simulated seconds per wall-clock second for each preset (1.0 is real
// time), with the event rate it produced. Runs each preset for a few simulated seconds, several
// rounds interleaved, and reports medians.
//
//   build/bin/bench_simulator [--seconds S] [--rounds R] [--threads N] [--json FILE]

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sim/simulator.hpp"

int main(int argc, char** argv) {
  using namespace imd::sim;
  CLI::App app{"simulated seconds per wall second, per preset"};
  double seconds = 4;
  int rounds = 3, threads = 2;
  std::string json_path, dir = "/tmp/imd-bench-sim";
  app.add_option("--seconds", seconds, "simulated seconds per run")->check(CLI::PositiveNumber);
  app.add_option("--rounds", rounds, "rounds; medians are reported")->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "rendering threads")->check(CLI::PositiveNumber);
  app.add_option("--json", json_path, "write the results as JSON here");
  app.add_option("--dir", dir, "scratch folder for the recordings");
  CLI11_PARSE(app, argc, argv);

  const auto presets = preset_names();
  std::vector<std::vector<double>> speed(presets.size()), rate(presets.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t i = 0; i < presets.size(); ++i) {
      SimulationConfig c = preset_config(presets[i]);
      c.duration_s = seconds;
      c.threads = threads;
      const auto s = simulate(c, dir + "/" + presets[i]);
      speed[i].push_back(s.duration_s / s.wall_s);
      rate[i].push_back(static_cast<double>(s.events) / s.duration_s / 1e6);
    }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  nlohmann::json results = nlohmann::json::array();
  std::printf("simulation speed (median of %d rounds of %.1f simulated s, %d rendering threads)\n", rounds, seconds, threads);
  std::printf("%-16s %16s %12s\n", "preset", "sim s / wall s", "M ev/s");
  for (std::size_t i = 0; i < presets.size(); ++i) {
    std::printf("%-16s %16.2f %12.2f\n", presets[i].c_str(), median(speed[i]), median(rate[i]));
    results.push_back({{"preset", presets[i]}, {"simulated_s_per_s", median(speed[i])}, {"mev_per_s", median(rate[i])},
                       {"runs", speed[i]}});
  }
  std::filesystem::remove_all(dir);
  if (!json_path.empty())
    std::ofstream(json_path) << nlohmann::json{{"benchmark", "simulator"}, {"seconds", seconds}, {"threads", threads},
                                               {"results", results}}.dump(2);
  return 0;
}
