#pragma once
// The event simulator: a head looking at a static room while the hand may turn a box, rendered
// at a rate that keeps every edge within half a pixel per frame, turned into events by the
// pixel model, with the ground truth a simulator knows (per-event label and image velocity, the
// object's box), the encoders, and a record of how it was made.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/simulation_config.hpp"

namespace imd::sim {

// What a simulation wrote.
struct SimulationSummary {
  std::uint64_t events = 0;         // all events
  std::uint64_t object_events = 0;  // of those, the moving objects'
  std::vector<std::uint64_t> events_by_object;  // [k]: object k's ([0] the background's)
  std::uint64_t noise_events = 0;   // of those, background activity
  std::uint64_t hot_pixel_events = 0;  // hot pixels'
  std::uint64_t flicker_events = 0;    // the flickering rectangle's
  std::uint64_t frames = 0;         // frames rendered
  double duration_s = 0;            // simulated seconds
  double wall_s = 0;                // seconds it took
};

// Called now and then with the simulated seconds done.
using SimulationProgress = std::function<void(double simulated_s, std::uint64_t events)>;

// Writes the recording folder `out_dir` (created if missing). Throws std::invalid_argument for
// impossible parameters, FormatError if a file cannot be written.
SimulationSummary simulate(const SimulationConfig& config, const std::string& out_dir,
                           const SimulationProgress& progress = {});

}  // namespace imd::sim
