#pragma once
// The live pipeline's shed policy: packet by packet, how much of the work to shed so that a
// label is out within a latency budget of its event's arrival however fast the events come.
// The levels, from none shed to all:
//   0 full:      every stage;
//   1 thinned:   the object stage fits the normal flow of one event in kThinnedFitEvery, whose
//                evidence counts that many times (the fits are its main cost); corners,
//                tracking and flow labels as ever, so the tracks keep their confirmations;
//   2 corners:   as 1, and no corner stage, so no tracking and no flow labels (the events reach
//                neither the corner surface nor the tracker, as if that sensor were blind
//                meanwhile);
//   3 whole:     no stage at all: each event still gets its label, from the objects' blobs of
//                the evidence before it, which fade within the support window.
// A packet runs at the lowest level at which the time it has already waited plus that level's
// predicted run time fits within kPlannedShare of the budget, else at level 3. The rule looks at
// the packet at hand alone, so it holds behind any queue (a driver's, a ROS subscriber's): a
// packet that waited long behind a slow run is shed more, and the cheaper levels drain the
// queue until packets are young enough to run fully again. A level's prediction is its recent
// runs' seconds per event; a level not yet run is predicted free, so it is tried when it is
// the first that might fit, and the predictions of the levels below the one run fade by
// kForget a packet, so that a level priced out by a slow spell (a cold cache, another program
// on the core) is tried again a few tens of packets later.

#include <array>
#include <cstddef>
#include <cstdint>

namespace imd {

enum class ShedLevel : std::uint8_t { full = 0, thinned = 1, corners = 2, whole = 3 };

class LoadShedder {
 public:
  static constexpr std::size_t kLevels = 4;
  // The part of the budget a run is planned into; the rest absorbs the prediction's error.
  static constexpr double kPlannedShare = 0.75;
  static constexpr double kForget = 0.95;
  // Levels 1 and 2 fit one event's normal flow in this many.
  static constexpr std::uint32_t kThinnedFitEvery = 8;
  // Throws std::invalid_argument unless 0 < budget_s <= 10.
  explicit LoadShedder(double budget_s);
  // The level for a packet of `events` whose oldest event arrived `waited_s` ago.
  ShedLevel level_for(std::size_t events, double waited_s) const;
  // A run of `events` at `level` took `seconds`: that level's prediction follows it.
  void measured(ShedLevel level, std::size_t events, double seconds);
  double budget_s() const { return budget_s_; }  // as given
  // A level's predicted seconds per event; 0 until it has run.
  double seconds_per_event(ShedLevel level) const { return seconds_per_event_[static_cast<std::size_t>(level)]; }

 private:
  double budget_s_;
  std::array<double, kLevels> seconds_per_event_{};
};

}  // namespace imd
