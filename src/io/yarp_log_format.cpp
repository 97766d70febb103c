#include "io/yarp_log_format.hpp"

#include <cmath>

#include "io/format_error.hpp"
#include "io/quoted_input.hpp"

namespace imd {

YarpLogReader::YarpLogReader(const std::string& path, std::optional<SensorGeometry> geometry, YarpOptions options,
                             std::int64_t reorder_window_us)
    : lines_(path), options_(options) {
  if (options.channel > 1) throw FormatError::in_file(path, "YARP channel must be 0 (left) or 1 (right)");
  if (!(options.tick_ns > 0)) throw FormatError::in_file(path, "YARP tick must be a positive number of ns");
  if (options.timestamp_bits < 8 || options.timestamp_bits > 31)
    throw FormatError::in_file(path, "YARP timestamp bits must be within 8..31");
  info_.path = path;
  info_.format = options.layout == YarpLayout::codec2017 ? "yarp (2017 codec)" : "yarp (24-bit codec)";
  info_.geometry = geometry.value_or(SensorGeometry{304, 240});  // the iCub's ATIS
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

bool YarpLogReader::decode_more(EventBuffer& out) {
  std::string_view line;
  if (!lines_.next(line)) return false;
  const std::uint64_t n = lines_.line_number();
  const auto fail = [&](const std::string& what) { return FormatError::at_line(lines_.path(), n, what); };
  if (line.find_first_not_of(" \t") == std::string_view::npos) return true;
  const auto open = line.find('('), close = line.rfind(')');
  std::string_view head[3];
  if (open == std::string_view::npos || close == std::string_view::npos || close < open ||
      split_fields(line.substr(0, open), head, 3) != 3 || head[2] != "AE")
    throw fail("expected `bottle_number yarp_time AE (ts addr ...)`");
  std::string_view body = line.substr(open + 1, close - open - 1);
  const std::int64_t ts_mask = (std::int64_t{1} << options_.timestamp_bits) - 1;
  std::size_t i = 0;
  std::int64_t words[2];
  int have = 0;
  while (i < body.size()) {
    while (i < body.size() && body[i] == ' ') ++i;
    if (i == body.size()) break;
    std::size_t j = body.find(' ', i);
    if (j == std::string_view::npos) j = body.size();
    if (!parse_int(body.substr(i, j - i), words[have])) throw fail("expected an integer, got " + quote_input(body.substr(i, j - i)));
    i = j;
    if (++have < 2) continue;
    have = 0;
    // Values are printed as signed 32-bit ints: the 2017 codec's set top bit makes them negative.
    const std::int64_t raw = (words[0] & 0xFFFFFFFFll) & ts_mask;
    const auto addr = static_cast<std::uint32_t>(words[1] & 0xFFFFFFFFll);
    if (raw < last_raw_) wrap_base_ += ts_mask + 1;
    last_raw_ = raw;
    std::uint32_t x, y, raw_p, channel;
    if (options_.layout == YarpLayout::codec2017) {
      raw_p = addr & 1;
      x = (addr >> 1) & 0x1FF;
      y = (addr >> 10) & 0xFF;
      channel = (addr >> 20) & 1;
    } else {
      if ((addr >> 24) & 1) continue;  // a skin (tactile) event
      raw_p = addr & 1;
      x = (addr >> 1) & 0x3FF;
      y = (addr >> 12) & 0x1FF;
      channel = (addr >> 22) & 1;
    }
    if (channel != options_.channel) continue;
    const auto ticks = static_cast<double>(wrap_base_ + raw);
    const Event e = make_event(static_cast<std::int64_t>(std::floor(ticks * options_.tick_ns / 1000.0)),
                               static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                               static_cast<std::uint8_t>(raw_p == 0 ? 1 : 0));
    validator_.check_at_line(e, n);
    out.push_back(e);
  }
  if (have != 0) throw fail("odd number of words inside AE (...): expected ts addr pairs");
  return true;
}

}  // namespace imd
