#pragma once
// Base of the readers that decode a file piece by piece: a subclass appends the events of its
// next piece of input (a block of words, a packet, a few lines) and read() hands them out, so a
// decoder never has to stop in the middle of a word that yields several events.

#include <cstddef>
#include <span>

#include "events/event.hpp"
#include "events/event_stream.hpp"

namespace imd {

class DecodingStream : public EventStream {
 public:
  const StreamInfo& info() const override { return info_; }
  std::size_t read(std::span<Event> out) override;

 protected:
  // Appends the events of the next piece of input to `out` (possibly none); false once the
  // input is exhausted.
  virtual bool decode_more(EventBuffer& out) = 0;
  StreamInfo info_;

 private:
  EventBuffer pending_;
  std::size_t pending_pos_ = 0;
  bool ended_ = false;
};

}  // namespace imd
