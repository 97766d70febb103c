#pragma once
// Real cameras deliver events slightly out of time order (USB packet boundaries, merged
// streams): an event a few µs before the one read just before it. Within a window behind the
// latest time so far, such events are put back in order here, and counted; further back, the
// input is refused as before. The output is the stable sort of the input by time (equal times
// keep their order), whatever the chunks it is read in, in memory bounded by the events of one
// window plus a block.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "events/event_stream.hpp"

namespace imd {

// How far back in time an event may be and still be put in order, unless the caller says.
inline constexpr std::int64_t kDefaultReorderWindowUs = 500;
// The widest window: its events are held in memory (at 10 M ev/s, 1 s is 160 MB).
inline constexpr std::int64_t kMaxReorderWindowUs = 1000000;

// What a ReorderingStream has put back in order so far.
struct ReorderCounts {
  std::uint64_t events = 0;  // events that came after an event with a later time, and were moved before it
  std::int64_t max_step_us = 0;  // the largest step back in time among them, µs (0 if none)
};

class ReorderingStream : public EventStream {
 public:
  // `window_us` in [0, kMaxReorderWindowUs]; 0 passes `inner` through unchanged (its reader
  // keeps strict order). Throws std::invalid_argument outside that range.
  ReorderingStream(std::unique_ptr<EventStream> inner, std::int64_t window_us);

  const StreamInfo& info() const override { return inner_->info(); }
  // The next events in time order. An event further back than the window behind the latest time
  // read so far throws FormatError naming the stream's path and the event's index (readers
  // opened with the same window refuse it first, naming its byte or line).
  std::size_t read(std::span<Event> out) override;
  double fraction_done() const override { return inner_->fraction_done(); }

  const ReorderCounts& counts() const { return counts_; }  // as of the events read from `inner` so far
  std::int64_t window_us() const { return window_; }      // as constructed

 private:
  std::size_t releasable() const;  // pending events no later event can go before
  void fill();                     // reads a block of `inner` into pending_, in order

  std::unique_ptr<EventStream> inner_;
  std::int64_t window_;
  EventBuffer pending_;    // sorted by time, stable; pending_[head_..] not yet handed out
  std::size_t head_ = 0;
  EventBuffer block_;      // what `inner` gave last
  std::int64_t latest_t_ = INT64_MIN;  // the latest time read from `inner`
  std::uint64_t arrived_ = 0;          // events read from `inner`
  bool ended_ = false;
  ReorderCounts counts_;
};

}  // namespace imd
