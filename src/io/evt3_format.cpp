#include "io/evt3_format.hpp"

#include "io/format_error.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

Evt3Reader::Evt3Reader(const std::string& path, std::optional<SensorGeometry> geometry)
    : input_(path), words_(1 << 17) {
  const PropheseeHeader h = read_prophesee_header(input_);
  if (!h.encoding.empty() && h.encoding != "EVT3")
    throw FormatError::in_file(path, "header says " + h.encoding + ", not EVT 3.0");
  info_.path = path;
  info_.format = "evt3";
  info_.geometry = raw_file_geometry(h, geometry, path);
  input_.require_whole_records(2, "a 16-bit word");
  validator_ = EventValidator(path, info_.geometry);
}

bool Evt3Reader::decode_more(EventBuffer& out) {
  const std::uint64_t base = input_.offset();
  const std::size_t n = input_.read_some(std::as_writable_bytes(std::span(words_))) / 2;
  if (n == 0) return false;
  out.reserve(n * 2);
  const auto emit = [&](std::uint32_t x, std::uint8_t p, std::size_t i) {
    const Event e = make_event((time_high_ << 12) | time_low_, static_cast<std::uint16_t>(x),
                               static_cast<std::uint16_t>(y_), p);
    validator_.check_at_byte(e, base + 2 * i);
    out.push_back(e);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t w = words_[i];
    switch (w >> 12) {
      case 0x0:
        y_ = w & 0x7FF;
        break;
      case 0x2:
        emit(w & 0x7FF, static_cast<std::uint8_t>((w >> 11) & 1), i);
        break;
      case 0x3:
        base_x_ = w & 0x7FF;
        base_p_ = static_cast<std::uint8_t>((w >> 11) & 1);
        break;
      case 0x4:
      case 0x5: {
        const unsigned bits = (w >> 12) == 0x4 ? 12 : 8;
        for (std::uint32_t mask = w & ((1u << bits) - 1); mask != 0; mask &= mask - 1)
          emit(base_x_ + static_cast<std::uint32_t>(__builtin_ctz(mask)), base_p_, i);
        base_x_ += bits;
        break;
      }
      case 0x6:
        time_low_ = w & 0xFFF;
        break;
      case 0x8: {
        time_high_ = clock_.unwrap(w & 0xFFF);
        if (time_high_ < 0)
          throw FormatError::at_byte(input_.path(), base + 2 * i, "time-high steps back (expected non-decreasing time)");
        break;
      }
      case 0xA:
      case 0xE:
      case 0xF:
        break;
      default:
        throw FormatError::at_byte(input_.path(), base + 2 * i,
                                   "unknown EVT 3.0 word type 0x" + std::string(1, "0123456789ABCDEF"[w >> 12]));
    }
  }
  return true;
}

}  // namespace imd
