#include "pipeline/load_shedder.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace imd {

namespace {

// Each run moves its level's prediction this far towards its own seconds per event: a few
// packets follow a change of scene, one slow packet (a page fault, a preempted thread) does not
// swing it.
constexpr double kFollow = 0.25;

}  // namespace

LoadShedder::LoadShedder(double budget_s) : budget_s_(budget_s) {
  if (!(budget_s > 0 && budget_s <= 10)) throw std::invalid_argument("latency budget " + std::to_string(budget_s) + " s: need 0 < budget <= 10 s");
}

ShedLevel LoadShedder::level_for(std::size_t events, double waited_s) const {
  for (std::size_t level = 0; level + 1 < kLevels; ++level)
    if (waited_s + static_cast<double>(events) * seconds_per_event_[level] <= kPlannedShare * budget_s_) return static_cast<ShedLevel>(level);
  return ShedLevel::whole;
}

void LoadShedder::measured(ShedLevel level, std::size_t events, double seconds) {
  if (events == 0) return;
  for (std::size_t below = 0; below < static_cast<std::size_t>(level); ++below) seconds_per_event_[below] *= kForget;
  double& predicted = seconds_per_event_[static_cast<std::size_t>(level)];
  const double per_event = std::max(0.0, seconds) / static_cast<double>(events);
  predicted = predicted == 0 ? per_event : predicted + kFollow * (per_event - predicted);
}

}  // namespace imd
