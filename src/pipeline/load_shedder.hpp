#pragma once
// The live pipeline's shed policy: packet by packet, how much of the work to shed so that a
// packet's labels are out within a latency budget of its hand-over however fast the events come.
// The levels, from none shed to all. The corner stage and tracking are most of a full run's
// time, so they are thinned first, by feeding them a fixed subsample of the events (every k-th
// of the stream): the tracks keep seeing corners at every moment, fewer of them, where skipping
// whole packets would cut every track's line fits into pieces.
//   0 full:     every stage, every event;
//   1 half:     the corner stage (and so tracking and flow labels) on one event in 2;
//   2 quarter:  on one event in 4;
//   3 eighth:   on one event in 8, and the object stage fits the normal flow of one event in 8,
//               whose evidence then counts 8 times;
//   4 whole:    no stage at all: each event still gets its label, at once (the events still
//               waiting for their label delay too), from the objects' blobs of the evidence
//               before it, which fade within the support window.
// The events left out of the corner stage are shed: the surface does not see them, so the
// corners found are not the full run's (and not after it, until the surface has refilled).
// Every event still goes through the object stage (but at level 4) and gets its label.
// A packet runs at the lowest level that both drains the queue in time and fits. Draining: the
// level's share u of the input's time (its predicted seconds per event, plus the caller's own
// between runs, times the input rate measured over the last packets' hand-overs) at most
// kKeepUp, and at most 1 - waited / plan, so that the events queued behind the time this packet
// has waited are out within the plan (kPlannedShare of the budget). Fitting: the time waited
// plus the level's predicted run within the plan. If none does, it runs at level 4. Draining
// first is what makes the levels steady under a steady overload: a level that merely keeps up
// would leave the queue at the edge of the budget, and every stall would then shed whole
// packets, cutting the tracks. The rule looks at the packet
// at hand and the recent arrivals alone, so it holds behind any queue (a driver's, a ROS
// subscriber's). A level's prediction is its recent runs' seconds per event, its first run
// aside (it warms the caches and starts threads); a level not yet measured is predicted free,
// so it is tried when it is the first that might do, and the
// predictions of the levels below the one run fade by kForget a packet, never below the one
// run's, so that a level priced out by a slow spell (a cold cache, another program on the core)
// is tried again a few tens of packets later.

#include <array>
#include <cstddef>
#include <cstdint>

namespace imd {

// How much of a packet's work is shed (the levels above).
enum class ShedLevel : std::uint8_t { full = 0, half = 1, quarter = 2, eighth = 3, whole = 4 };

// What runs at a level: the corner stage on one event in corner_every (0: none), the object
// stage's normal flow fitted for one event in fit_every (0: no object stage but labels).
struct ShedWork {
  std::uint32_t corner_every;  // the corner stage takes every corner_every-th event; 0: none
  std::uint32_t fit_every;     // the object stage fits every fit_every-th; 0: no object stage
};

// The shed rule: a prediction per level, the input rate and the caller's time, and the choice.
class LoadShedder {
 public:
  static constexpr std::size_t kLevels = 5;  // ShedLevel's values
  // What runs at `level`.
  static constexpr ShedWork work(ShedLevel level) {
    constexpr ShedWork table[kLevels] = {{1, 1}, {2, 1}, {4, 1}, {8, 8}, {0, 0}};
    return table[static_cast<std::size_t>(level)];
  }
  // The part of the budget a run is planned into; the rest absorbs the prediction's error.
  static constexpr double kPlannedShare = 0.75;
  // The share of the wall time a level may take of the input's to keep up.
  static constexpr double kKeepUp = 0.9;
  // A level below the one run has its prediction multiplied by this, per run.
  static constexpr double kForget = 0.95;
  // Throws std::invalid_argument unless 0 < budget_s <= 10.
  explicit LoadShedder(double budget_s);
  // A packet of `events` handed over at `arrival_s` (any fixed origin), for the input rate:
  // call it for each packet, before level_for.
  void arrived(std::size_t events, double arrival_s);
  // The caller spent `seconds` between the end of a run of `events` and the start of the next,
  // with the next packet already there (so not waiting for it): reading, writing the labels.
  void caller_time(std::size_t events, double seconds);
  // The caller's predicted seconds per event between runs; 0 until measured.
  double caller_seconds_per_event() const { return caller_seconds_per_event_; }
  // Events per second over the recent arrivals; 0 until two packets have arrived.
  double input_rate() const { return interval_s_ > 0 ? events_ / interval_s_ : 0; }
  // The level for a packet of `events` handed over `waited_s` ago.
  ShedLevel level_for(std::size_t events, double waited_s) const;
  // A run of `events` at `level` took `seconds`: that level's prediction follows it.
  void measured(ShedLevel level, std::size_t events, double seconds);
  double budget_s() const { return budget_s_; }  // as given
  // A level's predicted seconds per event; 0 until it has run twice.
  double seconds_per_event(ShedLevel level) const { return seconds_per_event_[static_cast<std::size_t>(level)]; }

 private:
  double budget_s_;
  std::array<double, kLevels> seconds_per_event_{};
  std::array<bool, kLevels> warmed_{};  // a level's first run is over
  double caller_seconds_per_event_ = 0;
  // The last arrival, and the recent packets' events and intervals (moving averages).
  bool arrived_ = false;
  double last_arrival_s_ = 0, events_ = 0, interval_s_ = 0;
};

}  // namespace imd
