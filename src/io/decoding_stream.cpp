#include "io/decoding_stream.hpp"

#include <algorithm>
#include <cstring>

namespace imd {

std::size_t DecodingStream::read(std::span<Event> out) {
  std::size_t filled = 0;
  while (filled < out.size()) {
    if (pending_pos_ == pending_.size()) {
      if (ended_) break;
      pending_.clear();
      pending_pos_ = 0;
      if (!decode_more(pending_)) ended_ = true;
      continue;
    }
    const std::size_t take = std::min(out.size() - filled, pending_.size() - pending_pos_);
    std::memcpy(out.data() + filled, pending_.data() + pending_pos_, take * sizeof(Event));
    filled += take;
    pending_pos_ += take;
  }
  return filled;
}

}  // namespace imd
