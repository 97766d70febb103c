// The ROS message decoders: the input as every message type imd reads from bags, in both
// encodings (ROS 1 and CDR), and its bytes as the events of a packet in every encoding.

#include "fuzz_input.hpp"
#include "io/bag/event_packet_decoder.hpp"
#include "io/bag/ros_messages.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imd;
  const std::span<const std::uint8_t> payload(data, size);
  const MessageSource source{"fuzz.bag", 0};
  for (const MessageEncoding encoding : {MessageEncoding::ros1, MessageEncoding::cdr}) {
    fuzz::expect_errors([&] { decode_event_array(payload, encoding, source); });
    fuzz::expect_errors([&] { decode_imu(payload, encoding, source); });
    fuzz::expect_errors([&] { decode_joint_state(payload, encoding, source); });
    fuzz::expect_errors([&] {
      const EventPacketMessage packet = decode_event_packet(payload, encoding, source);
      EventBuffer events;
      std::vector<TriggerEvent> triggers;
      EventPacketDecoder().decode(packet, source, events, triggers);
    });
  }
  for (const char* encoding : {"evt3", "libcaer_cmp", "mono", "trigger"}) {
    fuzz::expect_errors([&] {
      EventPacketMessage packet;
      packet.encoding = encoding;
      packet.time_base = size > 0 ? std::uint64_t{data[0]} << 56 : 0;  // near the clock's end, too
      packet.events = payload;
      EventBuffer events;
      std::vector<TriggerEvent> triggers;
      EventPacketDecoder decoder;
      decoder.decode(packet, source, events, triggers);
      decoder.decode(packet, source, events, triggers);  // the state carried into a second packet
    });
  }
  return 0;
}
