#pragma once
// A CPU corner detector that can also apply events to its surface without scoring them, and
// hand its surface over. The threaded detector's strips need both: each strip applies the events
// of its halo, so that its own events' windows see them, but scores only its own; and when the
// sensor is cut anew, each new strip starts from the columns the old ones held.

#include <cstdint>

#include "corners/corner_detector.hpp"

namespace imd {

// A one-thread CPU backend that can also score a chosen subset of its events (what the strips use).
class CpuCornerDetector : public CornerDetector {
 public:
  // Every event updates the surface, in order; the score of each event i whose scored[i] is
  // non-zero is written, in order, to the next element of `scores` (the corner decision is the
  // score against HarrisTables::threshold). Throws like process() at an event outside the sensor.
  virtual void score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) = 0;
  // Each pixel of columns [first, end) as its number in the sequence of events applied (1 for
  // the first, 0: never fired), plane by plane (two with split polarity), row by row, into
  // `numbers`, (end - first) x height x planes of them.
  void export_columns(int first, int end, std::uint64_t* numbers) const;
  // The surface becomes `numbers` (every column, laid out as export_columns writes them), and
  // `applied` the count of events applied so far: the next event is number applied + 1. The
  // non-zero numbers must be unique and at most `applied`; the scores that follow are those of
  // a detector whose pixels last fired in their order.
  virtual void import_surface(const std::uint64_t* numbers, std::uint64_t applied) = 0;

 protected:
  // The exact surface: `planes` planes of width x height sequence numbers, row by row.
  struct Surface {
    const std::uint64_t* numbers;  // planes x height x width, 0 where a pixel never fired
    int width;                     // pixels per row
    int height;                    // rows
    int planes;                    // 1, or 2 with split polarity
  };
  // The surface as it stands, for export_columns.
  virtual Surface surface() const = 0;
};

}  // namespace imd
