#pragma once
// A CPU corner detector that can also apply events to its surface without scoring them. The
// threaded detector's strips need it: each strip applies the events of its halo, so that its
// own events' windows see them, but scores only its own.

#include <cstdint>
#include <vector>

#include "corners/corner_detector.hpp"

namespace imd {

// A one-thread CPU backend that can also score a chosen subset of its events (what the strips use).
class CpuCornerDetector : public CornerDetector {
 public:
  // Every event updates the surface, in order; the score of each event i whose scored[i] is
  // non-zero is written, in order, to the next element of `scores` (the corner decision is the
  // score against HarrisTables::threshold). Throws like process() at an event outside the sensor.
  virtual void score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) = 0;
};

}  // namespace imd
