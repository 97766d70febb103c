#pragma once
// Prophesee DAT (CD events): a '%' header, one byte of event type and one of event size (8), then
// 8-byte records: uint32 µs timestamp (wrapping, unwrapped here) and a uint32 with x in bits
// 13-0, y in 27-14 and polarity in 31-28. Files without a size line come from the ATIS
// (304x240), as the N-CARS dataset does.

#include <optional>
#include <string>
#include <vector>

#include "io/binary_input.hpp"
#include "io/clock_unwrap.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"

namespace imd {

class DatReader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  DatReader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return input_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  BinaryInput input_;
  std::vector<std::uint32_t> words_;
  EventValidator validator_;
  ClockUnwrapper clock_{32};
};

}  // namespace imd
