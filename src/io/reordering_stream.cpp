#include "io/reordering_stream.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "io/format_error.hpp"

namespace imd {

namespace {

constexpr std::size_t kBlockEvents = 1 << 16;

bool earlier_time(std::int64_t t, const Event& e) { return t < e.t; }

}  // namespace

ReorderingStream::ReorderingStream(std::unique_ptr<EventStream> inner, std::int64_t window_us)
    : inner_(std::move(inner)), window_(window_us) {
  if (window_us < 0 || window_us > kMaxReorderWindowUs)
    throw std::invalid_argument("reorder window " + std::to_string(window_us) + " us is outside 0 to " + std::to_string(kMaxReorderWindowUs) + " us");
}

std::size_t ReorderingStream::releasable() const {
  if (ended_) return pending_.size() - head_;
  // An event still to come lies at or after latest_t_ - window_; one at exactly that time goes
  // after those pending at it (it came later), so those are final too.
  if (latest_t_ < INT64_MIN + window_) return 0;
  const std::int64_t final_t = latest_t_ - window_;
  const auto end = std::upper_bound(pending_.begin() + static_cast<std::ptrdiff_t>(head_), pending_.end(), final_t, earlier_time);
  return static_cast<std::size_t>(end - pending_.begin()) - head_;
}

void ReorderingStream::fill() {
  if (head_ == pending_.size()) {
    pending_.clear();
    head_ = 0;
  } else if (head_ >= pending_.size() / 2) {
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  block_.resize(kBlockEvents);
  const std::size_t n = inner_->read(block_);
  if (n == 0) {
    ended_ = true;
    return;
  }
  for (std::size_t i = 0; i < n; ++i, ++arrived_) {
    const Event& e = block_[i];
    if (e.t >= latest_t_) {
      pending_.push_back(e);
      latest_t_ = e.t;
      continue;
    }
    // Unsigned: exact for any two int64 times with e.t < latest_t_.
    const std::uint64_t step = static_cast<std::uint64_t>(latest_t_) - static_cast<std::uint64_t>(e.t);
    if (step > static_cast<std::uint64_t>(window_))
      throw FormatError::at_index(info().path, arrived_,
                                  "time goes back from " + std::to_string(latest_t_) + " us to " + std::to_string(e.t) + " us, " +
                                      std::to_string(step) + " us back, beyond the reorder window of " + std::to_string(window_) + " us");
    ++counts_.events;
    counts_.max_step_us = std::max(counts_.max_step_us, static_cast<std::int64_t>(step));
    pending_.insert(std::upper_bound(pending_.begin() + static_cast<std::ptrdiff_t>(head_), pending_.end(), e.t, earlier_time), e);
  }
}

std::size_t ReorderingStream::read(std::span<Event> out) {
  if (window_ == 0) return inner_->read(out);
  std::size_t filled = 0;
  while (filled < out.size()) {
    const std::size_t n = std::min(releasable(), out.size() - filled);
    if (n == 0) {
      if (ended_) break;
      fill();
      continue;
    }
    std::memcpy(out.data() + filled, pending_.data() + head_, n * sizeof(Event));
    head_ += n;
    filled += n;
  }
  return filled;
}

}  // namespace imd
