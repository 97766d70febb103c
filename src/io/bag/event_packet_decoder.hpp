#pragma once
// The events inside a topic of event_camera_msgs/EventPacket messages, decoded on the sensor's
// own clock. The encodings (event_camera_codecs' decoders are the reference):
//   evt3         Prophesee EVT 3.0 words (io/evt3_words.hpp); time_base unused; the sensor's
//                24-bit µs counter unwrapped across packets, from the first time-high.
//   libcaer_cmp  16-bit words, type in bits 15-12: 0x0 time-high (t << 12), 0x1 time-low,
//                0x2 x address (bits 10-0), 0x3 one event at (x, y bits 10-0, polarity bit 11),
//                0x4 vector base y (y, polarity), 0x5 an 8-bit mask of events at
//                (x, base + bit), after which the base advances by 8. Time restarts in every
//                packet: t = time_base (ns) + (high | low) µs.
//   mono         deprecated 64-bit little-endian words: dt bits 31-0 (ns), x bits 47-32,
//                y bits 62-48, polarity bit 63; t = time_base + dt (ns).
//   trigger      deprecated 64-bit little-endian words: dt bits 31-0 (ns), channel bits 62-48,
//                edge bit 63; t = time_base + dt (ns).
// Triggers (evt3's 0xA words, the trigger encoding) are kept apart from the events.

#include <cstdint>
#include <string>
#include <vector>

#include "events/event.hpp"
#include "io/bag/ros_messages.hpp"
#include "io/evt3_words.hpp"

namespace imd {

// One topic's decoder: it keeps the sensor's state (time, row, vector base) from one packet to
// the next, so feed it the topic's packets in order.
class EventPacketDecoder {
 public:
  // Appends the packet's events to `events` and its trigger edges to `triggers`, both with t in
  // µs of sensor time (rounded down), in the order the packet holds them. Throws FormatError at
  // `source` naming the word for an encoding imd does not decode, a word it cannot decode, or a
  // packet whose encoding differs from the topic's first.
  void decode(const EventPacketMessage& packet, const MessageSource& source, EventBuffer& events,
              std::vector<TriggerEvent>& triggers);

 private:
  std::string encoding_;  // the topic's, from its first packet
  Evt3WordDecoder evt3_{Evt3Rules{.skip_continued_4 = true, .wait_for_first_time = true}};
  std::uint16_t libcaer_x_ = 0;       // libcaer_cmp: the current column
  std::uint16_t libcaer_base_y_ = 0;  // libcaer_cmp: the vector base row
  std::uint8_t libcaer_base_p_ = 0;   // libcaer_cmp: the vector base polarity
};

}  // namespace imd
