#pragma once
// An evenly spread subset of a stream of unknown length, at most 2 x `limit` items: every
// stride-th item is kept, and the stride doubles (dropping every other kept item) when full.
// For figures of long recordings: their points stay readable and their memory bounded.

#include <cstddef>
#include <vector>

namespace imd {

template <typename T>
class EvenSample {
 public:
  explicit EvenSample(std::size_t limit) : limit_(limit < 1 ? 1 : limit) {}
  void add(const T& item) {
    if (seen_++ % stride_ != 0) return;
    kept_.push_back(item);
    if (kept_.size() < 2 * limit_) return;
    for (std::size_t i = 0; 2 * i < kept_.size(); ++i) kept_[i] = kept_[2 * i];
    kept_.resize((kept_.size() + 1) / 2);
    stride_ *= 2;
  }
  const std::vector<T>& items() const { return kept_; }
  std::size_t seen() const { return seen_; }

 private:
  std::size_t limit_, stride_ = 1, seen_ = 0;
  std::vector<T> kept_;
};

}  // namespace imd
