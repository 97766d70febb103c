#include "io/read_ahead_stream.hpp"

#include <algorithm>
#include <stdexcept>

namespace imd {

ReadAheadStream::ReadAheadStream(std::unique_ptr<EventStream> inner, std::size_t block_events)
    : inner_(std::move(inner)), ready_(block_events), spare_(block_events) {
  if (!inner_) throw std::invalid_argument("read-ahead: no stream");
  if (block_events == 0) throw std::invalid_argument("read-ahead: a block of 0 events");
  fetch();
}

ReadAheadStream::~ReadAheadStream() {
  if (in_flight_.valid()) in_flight_.wait();
}

void ReadAheadStream::fetch() {
  in_flight_ = std::async(std::launch::async, [this] {
    const std::size_t n = inner_->read(spare_);
    fraction_in_flight_ = inner_->fraction_done();
    return n;
  });
}

std::size_t ReadAheadStream::read(std::span<Event> out) {
  if (ready_next_ == ready_size_) {
    if (error_) std::rethrow_exception(error_);  // every read after an error throws it again
    if (!in_flight_.valid()) return 0;
    try {
      ready_size_ = in_flight_.get();
    } catch (...) {
      error_ = std::current_exception();
      throw;
    }
    ready_next_ = 0;
    fraction_ = fraction_in_flight_;
    if (ready_size_ == 0) return 0;
    std::swap(ready_, spare_);
    fetch();
  }
  const std::size_t n = std::min(out.size(), ready_size_ - ready_next_);
  std::copy_n(ready_.begin() + static_cast<std::ptrdiff_t>(ready_next_), n, out.begin());
  ready_next_ += n;
  return n;
}

}  // namespace imd
