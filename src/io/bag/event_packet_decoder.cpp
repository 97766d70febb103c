#include "io/bag/event_packet_decoder.hpp"

#include <cstring>

#include "events/time_arithmetic.hpp"
#include "io/format_error.hpp"

namespace imd {

namespace {

[[noreturn]] void fail(const MessageSource& source, const std::string& what) {
  throw FormatError::at_byte(source.path, source.offset, std::string(kEventPacket) + " field events: " + what);
}

// The packet's bytes as little-endian words of T (packets are not aligned in their payload).
template <typename T>
std::vector<T> words_of(const EventPacketMessage& packet, const MessageSource& source) {
  if (packet.events.size() % sizeof(T) != 0)
    fail(source, std::to_string(packet.events.size()) + " bytes of " + packet.encoding + " (expected whole " +
                     std::to_string(8 * sizeof(T)) + "-bit words)");
  std::vector<T> words(packet.events.size() / sizeof(T));
  if (!words.empty()) std::memcpy(words.data(), packet.events.data(), packet.events.size());
  return words;
}

// Sensor time in ns (an unsigned field) as µs of the events' signed clock.
std::int64_t ns_to_us(std::uint64_t ns, const MessageSource& source) {
  if (ns > static_cast<std::uint64_t>(INT64_MAX)) fail(source, "time " + std::to_string(ns) + " ns is past the clock's range");
  return floor_div(static_cast<std::int64_t>(ns), 1000);
}

// Sink of Evt3WordDecoder: events and triggers appended, a failure at the packet naming the word.
struct PacketSink {
  EventBuffer& events;
  std::vector<TriggerEvent>& triggers;
  const MessageSource& source;
  void event(const Event& e, std::size_t) { events.push_back(e); }
  void trigger(const TriggerEvent& t, std::size_t) { triggers.push_back(t); }
  [[noreturn]] void fail(std::size_t word, const std::string& what) {
    imd::fail(source, "evt3 word " + std::to_string(word) + ": " + what);
  }
};

}  // namespace

void EventPacketDecoder::decode(const EventPacketMessage& packet, const MessageSource& source, EventBuffer& events,
                                std::vector<TriggerEvent>& triggers) {
  if (encoding_.empty()) encoding_ = packet.encoding;
  if (packet.encoding != encoding_)
    fail(source, "encoding \"" + packet.encoding + "\" after packets of \"" + encoding_ + "\" (expected one per topic)");
  if (packet.is_bigendian) fail(source, "big-endian words (is_bigendian true) are not supported");
  if (encoding_ == "evt3") {
    PacketSink sink{events, triggers, source};
    evt3_.decode(words_of<std::uint16_t>(packet, source), sink);
  } else if (encoding_ == "libcaer_cmp") {
    const std::int64_t base_us = ns_to_us(packet.time_base, source);
    std::int64_t high = 0, low = 0;  // the time restarts in every packet
    const std::vector<std::uint16_t> words = words_of<std::uint16_t>(packet, source);
    for (std::size_t i = 0; i < words.size(); ++i) {
      const std::uint16_t w = words[i];
      switch (w >> 12) {
        case 0x0: high = std::int64_t{w & 0xFFFu} << 12; break;
        case 0x1: low = w & 0xFFF; break;
        case 0x2: libcaer_x_ = w & 0x7FF; break;
        case 0x3:
          events.push_back(make_event(base_us + (high | low), libcaer_x_, w & 0x7FF, static_cast<std::uint8_t>((w >> 11) & 1)));
          break;
        case 0x4:
          libcaer_base_y_ = w & 0x7FF;
          libcaer_base_p_ = static_cast<std::uint8_t>((w >> 11) & 1);
          break;
        case 0x5:
          for (std::uint32_t mask = w & 0xFFu; mask != 0; mask &= mask - 1)
            events.push_back(make_event(base_us + (high | low), libcaer_x_,
                                        static_cast<std::uint16_t>(libcaer_base_y_ + __builtin_ctz(mask)), libcaer_base_p_));
          libcaer_base_y_ = static_cast<std::uint16_t>(libcaer_base_y_ + 8);
          break;
        default:
          fail(source, "libcaer_cmp word " + std::to_string(i) + ": unknown type " + std::to_string(w >> 12));
      }
    }
  } else if (encoding_ == "mono" || encoding_ == "trigger") {
    const bool mono = encoding_ == "mono";
    ns_to_us(packet.time_base, source);  // adding a 32-bit dt to a valid base cannot wrap
    for (const std::uint64_t w : words_of<std::uint64_t>(packet, source)) {
      const std::int64_t t = ns_to_us(packet.time_base + (w & 0xFFFFFFFFu), source);
      const auto top = static_cast<std::uint8_t>(w >> 63);
      if (mono)
        events.push_back(make_event(t, static_cast<std::uint16_t>(w >> 32), static_cast<std::uint16_t>((w >> 48) & 0x7FFF), top));
      else
        triggers.push_back(TriggerEvent{t, top, static_cast<std::uint8_t>((w >> 48) & 0x7FFF)});
    }
  } else {
    fail(source, "encoding \"" + packet.encoding + "\" is not one imd decodes (evt3, libcaer_cmp, mono, trigger)");
  }
}

}  // namespace imd
