#pragma once
// Cuts an EventStream into consecutive slices by event count or by time window, holding at most
// one read-ahead block in memory (dv-processing's "stream slicing", for a pull-based reader).

#include <cstddef>
#include <cstdint>
#include <optional>

#include "events/event.hpp"
#include "events/event_stream.hpp"

namespace imd {

// Cuts a stream into slices by event count or by time (dv-processing's stream slicing).
class StreamSlicer {
 public:
  // Reads `stream` (which must outlive the slicer) `read_block` events at a time.
  explicit StreamSlicer(EventStream& stream, std::size_t read_block = 1 << 16);

  // The next `count` events (fewer only at the end). Returns false once the stream is exhausted.
  bool next_by_count(std::size_t count, EventBuffer& slice);

  // The events of the next window [start, start + duration_us); windows are back to back from
  // the first event's time (or `origin` if set before the first call). Empty windows inside the
  // stream are returned as empty slices so that time keeps its pace. False at the end.
  bool next_by_time(std::int64_t duration_us, EventBuffer& slice);

  // Where the first time window starts, µs (default: the first event's time).
  void set_origin(std::int64_t origin_us) { window_start_ = origin_us; }
  // Start of the window the last next_by_time call returned.
  std::int64_t last_window_start() const { return last_window_start_; }

 private:
  bool fill();  // ensure the read-ahead block has at least one event; false at end of stream
  EventStream& stream_;
  EventBuffer block_;
  std::size_t block_pos_ = 0;
  std::size_t block_len_ = 0;
  std::optional<std::int64_t> window_start_;
  std::int64_t last_window_start_ = 0;
};

}  // namespace imd
