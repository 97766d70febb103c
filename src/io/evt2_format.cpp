#include "io/evt2_format.hpp"

#include "io/format_error.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

namespace {
constexpr std::int64_t kMaxTime = (std::int64_t{1} << 34) - 1;  // what one time-high can hold
}  // namespace

Evt2Reader::Evt2Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us)
    : input_(path), words_(1 << 16) {
  const PropheseeHeader h = read_prophesee_header(input_);
  if (!h.encoding.empty() && h.encoding != "EVT2")
    throw FormatError::in_file(path, "header says " + h.encoding + ", not EVT 2.0");
  info_.path = path;
  info_.format = "evt2";
  info_.geometry = raw_file_geometry(h, geometry, path);
  input_.require_whole_records(4, "a 32-bit word");
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

bool Evt2Reader::decode_more(EventBuffer& out) {
  const std::uint64_t base = input_.offset();
  const std::size_t n = input_.read_some(std::as_writable_bytes(std::span(words_))) / 4;
  if (n == 0) return false;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t w = words_[i];
    switch (w >> 28) {
      case 0x0:
      case 0x1: {
        const Event e = make_event((time_high_ << 6) | ((w >> 22) & 0x3F), static_cast<std::uint16_t>((w >> 11) & 0x7FF),
                                   static_cast<std::uint16_t>(w & 0x7FF), static_cast<std::uint8_t>(w >> 28));
        validator_.check_at_byte(e, base + 4 * i);
        out.push_back(e);
        break;
      }
      case 0x8: {
        time_high_ = clock_.unwrap(w & 0x0FFFFFFF);
        if (time_high_ < 0)
          throw FormatError::at_byte(input_.path(), base + 4 * i, "time-high steps back (expected non-decreasing time)");
        break;
      }
      case 0xA:
      case 0xE:
      case 0xF:
        break;
      default:
        throw FormatError::at_byte(input_.path(), base + 4 * i,
                                   "unknown EVT 2.0 word type 0x" + std::string(1, "0123456789ABCDEF"[w >> 28]));
    }
  }
  return true;
}

Evt2Writer::Evt2Writer(const std::string& path, SensorGeometry geometry) : out_(path), validator_(path, geometry) {
  if (!geometry.valid() || geometry.width > 2048 || geometry.height > 2048)
    throw FormatError::in_file(path, "EVT 2.0 holds sensors up to 2048x2048, not " + geometry.to_string());
  out_.write("% evt 2.0\n% format EVT2;height=" + std::to_string(geometry.height) + ";width=" +
             std::to_string(geometry.width) + "\n% geometry " + geometry.to_string() +
             "\n% integrator_name imd\n% end\n");
}

void Evt2Writer::write(EventSpan events) {
  words_.clear();
  for (const Event& e : events) {
    validator_.check_at_index(e, count_);
    if (e.t < 0 || e.t > kMaxTime)
      throw FormatError::in_file(out_.path(), "event " + std::to_string(count_) + ": time " + std::to_string(e.t) +
                                                  " us does not fit EVT 2.0's 34-bit clock");
    ++count_;
    const std::int64_t high = e.t >> 6;
    if (high != time_high_) {
      words_.push_back(0x80000000u | static_cast<std::uint32_t>(high));
      time_high_ = high;
    }
    words_.push_back((static_cast<std::uint32_t>(e.p) << 28) | (static_cast<std::uint32_t>(e.t & 0x3F) << 22) |
                     (static_cast<std::uint32_t>(e.x) << 11) | e.y);
  }
  out_.write(std::as_bytes(std::span(words_)));
}

void Evt2Writer::commit() { out_.commit(); }

}  // namespace imd
