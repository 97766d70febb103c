#pragma once
// Prophesee EVT 3.0: a '%' header, then 16-bit little-endian words, type in bits 15-12:
// 0x0 y address, 0x2 one event (polarity bit 11, x 10-0), 0x3 vector base (polarity, x),
// 0x4 / 0x5 a 12- / 8-bit mask of events at base + bit (base then advances by 12 / 8),
// 0x6 time-low and 0x8 time-high (12 bits each, t = high << 12 | low: 24 bits that wrap every
// 2^24 µs and are unwrapped here), 0xA trigger, 0xE / 0xF vendor and continued words (skipped).

#include <optional>
#include <string>
#include <vector>

#include "io/binary_input.hpp"
#include "io/clock_unwrap.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"

namespace imd {

class Evt3Reader : public DecodingStream {
 public:
  Evt3Reader(const std::string& path, std::optional<SensorGeometry> geometry);

  double fraction_done() const override { return input_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  BinaryInput input_;
  std::vector<std::uint16_t> words_;
  EventValidator validator_;
  ClockUnwrapper clock_{12};     // of time-high; each wrap is 2^24 µs
  std::int64_t time_high_ = 0;  // unwrapped, in units of 4096 µs
  std::uint32_t time_low_ = 0;
  std::uint32_t y_ = 0;
  std::uint32_t base_x_ = 0;
  std::uint8_t base_p_ = 0;
};

}  // namespace imd
