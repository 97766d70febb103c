#pragma once
// Prophesee EVT 2.0: a '%' header, then 32-bit little-endian words, type in bits 31-28:
// 0x0 CD OFF / 0x1 CD ON (time-low 27-22, x 21-11, y 10-0), 0x8 time-high (bits 27-0, t = high
// << 6 | low), 0xA external trigger, 0xE / 0xF vendor words (skipped).

#include <optional>
#include <string>
#include <vector>

#include "io/atomic_output.hpp"
#include "io/binary_input.hpp"
#include "io/clock_unwrap.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"
#include "io/event_writer.hpp"

namespace imd {

class Evt2Reader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  Evt2Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return input_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  BinaryInput input_;
  std::vector<std::uint32_t> words_;
  EventValidator validator_;
  ClockUnwrapper clock_{28};    // of time-high; each wrap is 2^34 µs
  std::int64_t time_high_ = 0;  // unwrapped, in units of 64 µs
};

class Evt2Writer : public EventWriter {
 public:
  Evt2Writer(const std::string& path, SensorGeometry geometry);
  void write(EventSpan events) override;
  void commit() override;

 private:
  AtomicOutput out_;
  EventValidator validator_;
  std::int64_t time_high_ = -1;
  std::uint64_t count_ = 0;
  std::vector<std::uint32_t> words_;
};

}  // namespace imd
