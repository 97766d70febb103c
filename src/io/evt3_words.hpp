#pragma once
// The EVT 3.0 word decoder: a state machine over 16-bit words (the current row, vector base,
// time-high and time-low) that keeps its state from one span of words to the next, so a file
// read in blocks and a ROS topic of event packets decode alike. Word types, bits 15-12:
// 0x0 y address (bits 10-0); 0x2 one event (polarity bit 11, x bits 10-0); 0x3 vector base
// (polarity, x); 0x4 / 0x5 a 12- / 8-bit mask of events at base + bit (base then advances by
// 12 / 8); 0x6 time-low and 0x8 time-high (12 bits each, t = high << 12 | low: 24 bits that wrap
// every 2^24 µs and are unwrapped here); 0xA external trigger (value bit 0, channel bits 11-8);
// 0xE / 0xF vendor and continued words (skipped).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "events/event.hpp"
#include "io/clock_unwrap.hpp"

namespace imd {

// An external trigger edge as the sensor reports it, on the events' clock.
struct TriggerEvent {
  std::int64_t t = 0;      // µs
  std::uint8_t value = 0;  // the input's level after the edge: 1 rising, 0 falling
  std::uint8_t id = 0;     // the trigger input's channel
};

// Where the decoders differ. A Prophesee file is decoded strictly (any word type it does not
// know is an error); packets from the ROS event_camera drivers follow event_camera_codecs,
// whose decoder skips 0x7 (CONTINUED_4, which those drivers' sensors send) and drops whatever
// comes before the first time-high and time-low, when an event's time is not yet known.
struct Evt3Rules {
  bool skip_continued_4 = false;    // 0x7 skipped instead of rejected
  bool wait_for_first_time = false; // words before the first time-high + time-low ignored
};

class Evt3WordDecoder {
 public:
  explicit Evt3WordDecoder(Evt3Rules rules = {}) : rules_(rules) {}

  // Decodes `words` in order, calling sink.event(const Event&, std::size_t word) for each
  // event, sink.trigger(const TriggerEvent&, std::size_t word) for each trigger edge and
  // sink.fail(std::size_t word, const std::string& what) (which must throw) for a word that
  // cannot be decoded; `word` is the index into `words`.
  template <typename Sink>
  void decode(std::span<const std::uint16_t> words, Sink& sink);

 private:
  static std::string hex_digit(std::uint32_t v) { return std::string(1, "0123456789ABCDEF"[v & 0xF]); }

  Evt3Rules rules_;
  bool time_known_ = false;     // a time-high and then a time-low seen (wait_for_first_time)
  bool time_high_seen_ = false;
  ClockUnwrapper clock_{12};    // of time-high; each wrap is 2^24 µs
  std::int64_t time_high_ = 0;  // unwrapped, in units of 4096 µs
  std::uint32_t time_low_ = 0;
  std::uint32_t y_ = 0;
  std::uint32_t base_x_ = 0;
  std::uint8_t base_p_ = 0;
};

template <typename Sink>
void Evt3WordDecoder::decode(std::span<const std::uint16_t> words, Sink& sink) {
  const auto emit = [&](std::uint32_t x, std::uint8_t p, std::size_t i) {
    sink.event(make_event((time_high_ << 12) | time_low_, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y_), p), i);
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    const std::uint32_t w = words[i];
    const std::uint32_t type = w >> 12;
    if (rules_.wait_for_first_time && !time_known_ && type != 0x6 && type != 0x8) continue;
    switch (type) {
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
        const unsigned bits = type == 0x4 ? 12 : 8;
        for (std::uint32_t mask = w & ((1u << bits) - 1); mask != 0; mask &= mask - 1)
          emit(base_x_ + static_cast<std::uint32_t>(__builtin_ctz(mask)), base_p_, i);
        base_x_ += bits;
        break;
      }
      case 0x6:
        time_low_ = w & 0xFFF;
        if (time_high_seen_) time_known_ = true;
        break;
      case 0x8:
        time_high_ = clock_.unwrap(w & 0xFFF);
        if (time_high_ < 0) sink.fail(i, "time-high steps back (expected non-decreasing time)");
        time_high_seen_ = true;
        break;
      case 0xA:
        sink.trigger(TriggerEvent{(time_high_ << 12) | time_low_, static_cast<std::uint8_t>(w & 1),
                                  static_cast<std::uint8_t>((w >> 8) & 0xF)},
                     i);
        break;
      case 0x7:
        if (!rules_.skip_continued_4) sink.fail(i, "unknown EVT 3.0 word type 0x7");
        break;
      case 0xE:
      case 0xF:
        break;
      default:
        sink.fail(i, "unknown EVT 3.0 word type 0x" + hex_digit(type));
    }
  }
}

}  // namespace imd
