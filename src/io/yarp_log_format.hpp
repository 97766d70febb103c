#pragma once
// IIT YARP `data.log` of the iCub's ATIS cameras: lines `bottle_number yarp_time AE (ts addr ts
// addr ...)`. Timestamps count ticks (80 ns on the ATIS, 128 ns on the DVS) and wrap (24 bits in
// the 2017 codec, 30 bits later); a decrease of the raw value is one more wrap. Two address
// layouts exist:
//   2017:  (channel << 20) | (y << 10) | (x << 1) | p            x 9 bits, y 8 bits
//   24bit: p bit 0, x bits 1-10, y bits 12-20, corner 21, channel 22, type 23, skin 24
// In raw ATIS data p = 0 is ON; imd's p is 1 for ON. Skin (tactile) events are dropped, and so
// are events of the other camera channel.

#include <optional>
#include <string>

#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"
#include "io/line_reader.hpp"

namespace imd {

enum class YarpLayout { codec2017, bits24 };

struct YarpOptions {
  YarpLayout layout = YarpLayout::codec2017;
  unsigned channel = 0;       // 0 left, 1 right
  double tick_ns = 80.0;      // ATIS; 128 for the DVS
  unsigned timestamp_bits = 24;  // 2017 codec; 30 for later ones
};

class YarpLogReader : public DecodingStream {
 public:
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  YarpLogReader(const std::string& path, std::optional<SensorGeometry> geometry, YarpOptions options = {},
                std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return lines_.fraction_done(); }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  LineReader lines_;
  YarpOptions options_;
  EventValidator validator_;
  std::int64_t wrap_base_ = 0;
  std::int64_t last_raw_ = -1;
};

}  // namespace imd
