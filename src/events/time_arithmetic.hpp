#pragma once
// Arithmetic on the events' microsecond clock that stays defined over its whole range: time cut
// into steps (floor division, so negative times step like positive ones) and sums held at the
// clock's ends instead of overflowing.

#include <cmath>
#include <cstdint>
#include <limits>

namespace imd {

// floor(a / b) for b > 0.
inline std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); }

// a + b (b >= 0), held at the clock's last time.
inline std::int64_t saturating_add(std::int64_t a, std::int64_t b) {
  return a > std::numeric_limits<std::int64_t>::max() - b ? std::numeric_limits<std::int64_t>::max() : a + b;
}

// a − b (b >= 0), held at the clock's first time.
inline std::int64_t saturating_sub(std::int64_t a, std::int64_t b) {
  return a < std::numeric_limits<std::int64_t>::min() + b ? std::numeric_limits<std::int64_t>::min() : a - b;
}

// Seconds as whole microseconds.
inline std::int64_t microseconds(double s) { return static_cast<std::int64_t>(std::llround(s * 1e6)); }

}  // namespace imd
