#include "io/evt3_format.hpp"

#include <algorithm>

#include "io/format_error.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

Evt3Reader::Evt3Reader(const std::string& path, std::optional<SensorGeometry> geometry, std::int64_t reorder_window_us)
    : input_(path), words_(1 << 17) {
  const PropheseeHeader h = read_prophesee_header(input_);
  if (!h.encoding.empty() && h.encoding != "EVT3")
    throw FormatError::in_file(path, "header says " + h.encoding + ", not EVT 3.0");
  info_.path = path;
  info_.format = "evt3";
  info_.geometry = raw_file_geometry(h, geometry, path);
  input_.require_whole_records(2, "a 16-bit word");
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
}

namespace {

// Events checked and appended, each failure at the byte of its word.
struct FileSink {
  EventValidator& validator;
  EventBuffer& out;
  const std::string& path;
  std::uint64_t base;  // the byte offset of word 0
  void event(const Event& e, std::size_t i) {
    validator.check_at_byte(e, base + 2 * i);
    out.push_back(e);
  }
  void trigger(const TriggerEvent&, std::size_t) {}
  [[noreturn]] void fail(std::size_t i, const std::string& what) { throw FormatError::at_byte(path, base + 2 * i, what); }
};

}  // namespace

bool Evt3Reader::decode_more(EventBuffer& out) {
  const std::uint64_t base = input_.offset();
  const std::size_t n = input_.read_some(std::as_writable_bytes(std::span(words_))) / 2;
  if (n == 0) return false;
  out.reserve(n * 2);
  FileSink sink{validator_, out, input_.path(), base};
  decoder_.decode(std::span<const std::uint16_t>(words_.data(), n), sink);
  return true;
}

namespace {

constexpr std::int64_t kMaxEvt3Time = (std::int64_t{1} << 34) - 1;  // as EVT 2.0's; bounds the time-high steps from 0
// Time-high words are written at least every quarter of the 24-bit clock's wrap (1024 of its
// 4096 steps): a decoder counts a wrap where time-high decreases, and a gap of half a wrap or more
// without a word would hide one (imd's reader takes a decrease of less than half a wrap for
// damage).
constexpr std::int64_t kMaxTimeHighStep = 1024;
constexpr std::uint16_t kWordY = 0x0000, kWordX = 0x2000, kWordVectorBase = 0x3000, kWordVector12 = 0x4000, kWordTimeLow = 0x6000,
                        kWordTimeHigh = 0x8000;
constexpr unsigned kVectorBits = 12;

}  // namespace

Evt3Writer::Evt3Writer(const std::string& path, SensorGeometry geometry) : out_(path), validator_(path, geometry) {
  if (!geometry.valid() || geometry.width > 2048 || geometry.height > 2048)
    throw FormatError::in_file(path, "EVT 3.0 holds sensors up to 2048x2048 (11-bit addresses), not " + geometry.to_string());
  out_.write("% evt 3.0\n% format EVT3;height=" + std::to_string(geometry.height) + ";width=" + std::to_string(geometry.width) +
             "\n% geometry " + geometry.to_string() + "\n% integrator_name imd\n% end\n");
}

void Evt3Writer::write_time(std::int64_t t) {
  const std::int64_t high = t >> 12;
  if (high != time_high_) {
    // From the decoder's start at 0, or the last word, in steps no decoder can take for a wrap.
    for (std::int64_t step = std::max<std::int64_t>(time_high_, 0); high - step > kMaxTimeHighStep;) {
      step += kMaxTimeHighStep;
      words_.push_back(static_cast<std::uint16_t>(kWordTimeHigh | (step & 0xFFF)));
    }
    words_.push_back(static_cast<std::uint16_t>(kWordTimeHigh | (high & 0xFFF)));
    time_high_ = high;
    time_low_ = -1;  // some decoders (OpenEB's) take time-low as 0 after a time-high until the next time-low
  }
  if ((t & 0xFFF) != time_low_) {
    time_low_ = t & 0xFFF;
    words_.push_back(static_cast<std::uint16_t>(kWordTimeLow | time_low_));
  }
}

void Evt3Writer::write(EventSpan events) {
  for (const Event& e : events) {  // all checked first, so that a refused span writes nothing
    validator_.check_at_index(e, count_);
    if (e.t < 0 || e.t > kMaxEvt3Time)
      throw FormatError::in_file(out_.path(), "event " + std::to_string(count_) + ": time " + std::to_string(e.t) +
                                                  " us is outside the 0 to 2^34 - 1 us that imd writes as EVT 3.0");
    ++count_;
  }
  words_.clear();
  // Events of one time, row and polarity with rising x in the window of a vector word: the
  // decoder gives a vector's events in rising x, so only runs already in that order are packed.
  const auto continues_run = [&](std::size_t i) {
    return i < events.size() && events[i].t == events[i - 1].t && events[i].y == events[i - 1].y && events[i].p == events[i - 1].p &&
           events[i].x > events[i - 1].x;
  };
  for (std::size_t i = 0; i < events.size();) {
    const Event& e = events[i];
    write_time(e.t);
    if (e.y != y_) {
      y_ = e.y;
      words_.push_back(static_cast<std::uint16_t>(kWordY | e.y));
    }
    const std::uint16_t polarity = static_cast<std::uint16_t>(e.p << 11);
    if (!continues_run(i + 1) || events[i + 1].x - e.x >= static_cast<int>(kVectorBits)) {
      words_.push_back(static_cast<std::uint16_t>(kWordX | polarity | e.x));
      ++i;
      continue;
    }
    // A vector base, then one 12-bit mask per window while the run reaches into it.
    words_.push_back(static_cast<std::uint16_t>(kWordVectorBase | polarity | e.x));
    std::uint32_t base = e.x;
    const auto reaches_window = [&] { return continues_run(i) && events[i].x < base + kVectorBits; };
    do {
      std::uint16_t mask = 0;
      do {
        mask = static_cast<std::uint16_t>(mask | (1u << (events[i].x - base)));
        ++i;
      } while (reaches_window());
      words_.push_back(static_cast<std::uint16_t>(kWordVector12 | mask));
      base += kVectorBits;
    } while (reaches_window());
  }
  out_.write(std::as_bytes(std::span(words_)));
}

void Evt3Writer::commit() { out_.commit(); }

}  // namespace imd
