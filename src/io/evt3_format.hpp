#pragma once
// Prophesee EVT 3.0 files: a '%' header, then 16-bit little-endian words (io/evt3_words.hpp
// decodes them; triggers are skipped).

#include <optional>
#include <string>
#include <vector>

#include "io/binary_input.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"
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

}  // namespace imd
