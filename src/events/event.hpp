#pragma once
// The record every stage starts from: one brightness change at one pixel.

#include <cstdint>
#include <span>
#include <vector>

namespace imd {

// t: microseconds (OpenEB / dv-processing convention); p: 1 = ON (brighter), 0 = OFF.
// The explicit reserved bytes make the 16-byte layout fully defined, so a buffer of events is
// also the native file format's record array (no indeterminate padding reaches a file).
struct Event {
  std::int64_t t = 0;                    // µs
  std::uint16_t x = 0;                   // pixel column, from the left
  std::uint16_t y = 0;                   // pixel row, from the top
  std::uint8_t p = 0;                    // polarity: 1 ON, 0 OFF
  std::uint8_t reserved[3] = {0, 0, 0};  // zero

  // Equal time, position and polarity (the reserved bytes aside).
  friend bool operator==(const Event& a, const Event& b) {
    return a.t == b.t && a.x == b.x && a.y == b.y && a.p == b.p;
  }
};
static_assert(sizeof(Event) == 16, "Event is the 16-byte native record");

using EventBuffer = std::vector<Event>;        // events owned, in time order
using EventSpan = std::span<const Event>;      // events borrowed for a call, in time order

// An event with its reserved bytes zero.
inline Event make_event(std::int64_t t, std::uint16_t x, std::uint16_t y, std::uint8_t p) {
  Event e;
  e.t = t;
  e.x = x;
  e.y = y;
  e.p = p;
  return e;
}

}  // namespace imd
