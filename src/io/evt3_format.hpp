#pragma once
// Prophesee EVT 3.0 files: a '%' header, then 16-bit little-endian words (io/evt3_words.hpp
// decodes them; triggers are skipped). The writer encodes as a Gen4 camera does: time-high and
// time-low words when the clock moves, a y word when the row changes, and runs of events of one
// time, row and polarity as vector words.

#include <optional>
#include <string>
#include <vector>

#include "io/atomic_output.hpp"
#include "io/binary_input.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"
#include "io/event_writer.hpp"
#include "io/evt3_words.hpp"

namespace imd {

class Evt3Reader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  Evt3Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return input_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  BinaryInput input_;
  std::vector<std::uint16_t> words_;
  EventValidator validator_;
  Evt3WordDecoder decoder_;
};

class Evt3Writer : public EventWriter {
 public:
  // Throws FormatError naming `path` for a sensor over 2048 a side (EVT 3.0's addresses are 11 bits).
  Evt3Writer(const std::string& path, SensorGeometry geometry);
  // Refuses, naming the event, one outside the sensor, back in time, or outside 0 .. 2^34 - 1 µs.
  void write(EventSpan events) override;
  void commit() override;

 private:
  void write_time(std::int64_t t);

  AtomicOutput out_;
  EventValidator validator_;
  std::uint64_t count_ = 0;        // events written, to name a refused one
  std::int64_t time_high_ = -1;    // the last time-high written (unwrapped, units of 4096 µs); -1 none
  std::int64_t time_low_ = -1;     // the last time-low written; -1 none since the last time-high
  std::int32_t y_ = -1;            // the last row written
  std::vector<std::uint16_t> words_;
};

}  // namespace imd
