#pragma once
// Reading and decoding on a thread of its own, one block ahead of whoever reads the stream: the
// next block is being read while the caller works on this one. The events, their order and the
// errors are the wrapped stream's; an error is thrown by the read that would have returned the
// events after it.

#include <cstddef>
#include <exception>
#include <future>
#include <memory>

#include "events/event_stream.hpp"

namespace imd {

class ReadAheadStream : public EventStream {
 public:
  // Reads `inner` in blocks of `block_events`.
  ReadAheadStream(std::unique_ptr<EventStream> inner, std::size_t block_events = 1 << 16);
  ~ReadAheadStream() override;  // waits for the block in flight

  const StreamInfo& info() const override { return inner_->info(); }
  std::size_t read(std::span<Event> out) override;
  // The wrapped stream's, as of the block handed out last.
  double fraction_done() const override { return fraction_; }

 private:
  void fetch();  // starts reading the next block into spare_

  std::unique_ptr<EventStream> inner_;
  EventBuffer ready_, spare_;
  std::size_t ready_size_ = 0, ready_next_ = 0;
  std::future<std::size_t> in_flight_;  // fills spare_; invalid once the stream has ended
  double fraction_ = 0, fraction_in_flight_ = 0;
  std::exception_ptr error_;  // the wrapped stream's, once thrown
};

}  // namespace imd
