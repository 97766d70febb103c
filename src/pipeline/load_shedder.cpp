#include "pipeline/load_shedder.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>

namespace imd {

namespace {

// Each run moves its level's prediction this far towards its own seconds per event, counted
// as at most kStall times the prediction: a few packets follow a change of scene, one stalled
// run (a page fault, another program's turn on the core) does not price a level out for long.
constexpr double kFollow = 0.25;
constexpr double kStall = 2;

// The prediction moved towards `sample`.
void follow(double& predicted, double sample) {
  if (predicted == 0) predicted = sample;
  else predicted += kFollow * (std::min(sample, kStall * predicted) - predicted);
}

}  // namespace

LoadShedder::LoadShedder(double budget_s) : budget_s_(budget_s) {
  if (!(budget_s > 0 && budget_s <= 10)) throw std::invalid_argument("latency budget " + std::to_string(budget_s) + " s: need 0 < budget <= 10 s");
}

void LoadShedder::arrived(std::size_t events, double arrival_s) {
  if (arrived_ && arrival_s > last_arrival_s_) {
    const double interval = arrival_s - last_arrival_s_, n = static_cast<double>(events);
    if (interval_s_ == 0) {
      events_ = n;
      interval_s_ = interval;
    } else {
      events_ += kFollow * (n - events_);
      interval_s_ += kFollow * (interval - interval_s_);
    }
  }
  arrived_ = true;
  last_arrival_s_ = std::max(last_arrival_s_, arrival_s);
}

void LoadShedder::caller_time(std::size_t events, double seconds) {
  if (events == 0) return;
  follow(caller_seconds_per_event_, std::max(0.0, seconds) / static_cast<double>(events));
}

ShedLevel LoadShedder::level_for(std::size_t events, double waited_s) const {
  const double rate = input_rate(), planned_s = kPlannedShare * budget_s_;
  // A level whose time is a share u of the input's drains the waited_s × rate events queued in
  // waited_s · u / (1 - u): the oldest of them is out within the plan when u <= 1 - waited / plan.
  const double drains = std::min(kKeepUp, 1 - waited_s / planned_s);
  for (std::size_t level = 0; level + 1 < kLevels; ++level) {
    const double per_event = seconds_per_event_[level];
    if ((per_event + caller_seconds_per_event_) * rate <= drains && waited_s + static_cast<double>(events) * per_event <= planned_s)
      return static_cast<ShedLevel>(level);
  }
  return ShedLevel::whole;
}

void LoadShedder::measured(ShedLevel level, std::size_t events, double seconds) {
  if (events == 0) return;
  const auto run = static_cast<std::size_t>(level);
  if (std::exchange(warmed_[run], true)) follow(seconds_per_event_[run], std::max(0.0, seconds) / static_cast<double>(events));
  // A fuller level costs at least what this one does: its prediction fades no lower.
  for (std::size_t below = 0; below < run; ++below)
    seconds_per_event_[below] = std::max(seconds_per_event_[run], seconds_per_event_[below] * kForget);
}

}  // namespace imd
