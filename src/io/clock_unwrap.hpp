#pragma once
// Unwrapping of a sensor's wrapping counter. A decrease of more than half the counter's range is
// a wrap; a smaller one is time going back, which a corrupt file shows and a real clock never does.

#include <cstdint>

namespace imd {

class ClockUnwrapper {
 public:
  explicit ClockUnwrapper(unsigned bits) : range_(std::int64_t{1} << bits) {}
  // Returns the unwrapped value, or -1 if `raw` steps back by less than half the range.
  std::int64_t unwrap(std::uint64_t raw) {
    const auto r = static_cast<std::int64_t>(raw);
    if (r < last_) {
      if (last_ - r < range_ / 2) return -1;
      base_ += range_;
    }
    last_ = r;
    return base_ + r;
  }

 private:
  std::int64_t range_;
  std::int64_t base_ = 0;
  std::int64_t last_ = 0;
};

}  // namespace imd
