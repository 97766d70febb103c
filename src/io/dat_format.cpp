#include "io/dat_format.hpp"

#include <array>

#include "io/format_error.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

DatReader::DatReader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us)
    : input_(path), words_(1 << 16) {
  const PropheseeHeader h = read_prophesee_header(input_);
  info_.path = path;
  info_.format = "dat";
  info_.geometry = geometry ? *geometry : h.geometry.value_or(SensorGeometry{304, 240});
  std::array<std::byte, 2> type_size;
  input_.read_exact(type_size, "the event type and size bytes after the header");
  if (std::to_integer<int>(type_size[1]) != 8)
    throw FormatError::at_byte(path, input_.offset() - 1,
                               "event size " + std::to_string(std::to_integer<int>(type_size[1])) + " (expected 8)");
  input_.require_whole_records(8, "an 8-byte event");
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

bool DatReader::decode_more(EventBuffer& out) {
  const std::uint64_t base = input_.offset();
  const std::size_t n = input_.read_some(std::as_writable_bytes(std::span(words_))) / 8;
  if (n == 0) return false;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t raw_t = words_[2 * i], w = words_[2 * i + 1];
    const std::int64_t t = clock_.unwrap(raw_t);
    if (t < 0) throw FormatError::at_byte(input_.path(), base + 8 * i, "timestamp steps back (expected non-decreasing time)");
    const std::uint32_t x = w & 0x3FFF, y = (w >> 14) & 0x3FFF, p = w >> 28;
    if (p > 1)
      throw FormatError::at_byte(input_.path(), base + 8 * i + 4, "polarity " + std::to_string(p) + " (expected 0 or 1)");
    const Event e = make_event(t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                               static_cast<std::uint8_t>(p));
    validator_.check_at_byte(e, base + 8 * i);
    out.push_back(e);
  }
  return true;
}

}  // namespace imd
