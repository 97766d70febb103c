#include "events/stream_slicer.hpp"

#include <algorithm>
#include <stdexcept>

namespace imd {

StreamSlicer::StreamSlicer(EventStream& stream, std::size_t read_block)
    : stream_(stream), block_(std::max<std::size_t>(read_block, 1)) {}

bool StreamSlicer::fill() {
  if (block_pos_ < block_len_) return true;
  block_len_ = stream_.read(block_);
  block_pos_ = 0;
  return block_len_ > 0;
}

bool StreamSlicer::next_by_count(std::size_t count, EventBuffer& slice) {
  if (count == 0) throw std::invalid_argument("slice count must be positive");
  slice.clear();
  while (slice.size() < count && fill()) {
    const std::size_t take = std::min(count - slice.size(), block_len_ - block_pos_);
    slice.insert(slice.end(), block_.begin() + static_cast<std::ptrdiff_t>(block_pos_),
                 block_.begin() + static_cast<std::ptrdiff_t>(block_pos_ + take));
    block_pos_ += take;
  }
  return !slice.empty();
}

bool StreamSlicer::next_by_time(std::int64_t duration_us, EventBuffer& slice) {
  if (duration_us <= 0) throw std::invalid_argument("slice duration must be positive");
  slice.clear();
  if (!fill()) return false;
  if (!window_start_) window_start_ = block_[block_pos_].t;
  const std::int64_t start = *window_start_;
  const std::int64_t end = start + duration_us;
  while (fill()) {
    const Event* first = block_.data() + block_pos_;
    const Event* last = block_.data() + block_len_;
    const Event* stop =
        std::lower_bound(first, last, end, [](const Event& e, std::int64_t t) { return e.t < t; });
    slice.insert(slice.end(), first, stop);
    block_pos_ += static_cast<std::size_t>(stop - first);
    if (stop != last) break;  // the window closed inside this block
  }
  last_window_start_ = start;
  window_start_ = end;
  return true;
}

}  // namespace imd
