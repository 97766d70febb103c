// The ROS message decoders on payloads built here from the encodings' rules (ROS 1: packed
// little-endian, uint32 counts; CDR: encapsulation header, each field aligned to its size from
// the byte after it, strings counted with their NUL), independently of the decoders' code.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "io/bag/event_packet_decoder.hpp"
#include "io/bag/ros_messages.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

using Payload = std::vector<std::uint8_t>;

// A message serialised field by field in one encoding.
class MessageBytes {
 public:
  explicit MessageBytes(MessageEncoding encoding, bool big_endian = false)
      : cdr_(encoding == MessageEncoding::cdr), big_(big_endian) {
    if (cdr_) out_ = {0x00, static_cast<std::uint8_t>(big_endian ? 0x00 : 0x01), 0x00, 0x00};
  }
  template <typename T>
  MessageBytes& put(T v) {
    if (cdr_)
      while ((out_.size() - 4) % sizeof(T) != 0) out_.push_back(0);
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big_) std::reverse(b, b + sizeof(T));
    out_.insert(out_.end(), b, b + sizeof(T));
    return *this;
  }
  MessageBytes& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    out_.insert(out_.end(), s.begin(), s.end());
    if (cdr_) out_.push_back(0);
    return *this;
  }
  MessageBytes& time(std::int32_t sec, std::uint32_t nsec) {
    if (cdr_)
      put<std::int32_t>(sec);
    else
      put<std::uint32_t>(static_cast<std::uint32_t>(sec));
    return put<std::uint32_t>(nsec);
  }
  MessageBytes& header(std::uint32_t seq, std::int32_t sec, std::uint32_t nsec, const std::string& frame) {
    if (!cdr_) put<std::uint32_t>(seq);
    time(sec, nsec);
    return str(frame);
  }
  MessageBytes& bytes(const Payload& b) {
    put<std::uint32_t>(static_cast<std::uint32_t>(b.size()));
    out_.insert(out_.end(), b.begin(), b.end());
    return *this;
  }
  const Payload& payload() const { return out_; }

 private:
  bool cdr_, big_;
  Payload out_;
};

const MessageSource kSource{"/data/run.bag", 4096};
const std::string kAt = "/data/run.bag: byte 4096: ";

struct TestEvent {
  std::uint16_t x, y;
  std::int32_t sec;
  std::uint32_t nsec;
  bool p;
};

Payload event_array(MessageEncoding enc, const std::string& frame, const std::vector<TestEvent>& events, bool big = false) {
  MessageBytes m(enc, big);
  m.header(7, 100, 500000000, frame).put<std::uint32_t>(180).put<std::uint32_t>(240).put<std::uint32_t>(
      static_cast<std::uint32_t>(events.size()));
  for (const TestEvent& e : events) m.put(e.x).put(e.y).time(e.sec, e.nsec).put<std::uint8_t>(e.p ? 1 : 0);
  return m.payload();
}

const std::vector<TestEvent> kEvents = {{3, 4, 100, 500001999, true}, {239, 179, 100, 500002000, false}, {0, 0, 101, 0, true}};

void expect_events(const EventBuffer& got) {
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], make_event(100500001, 3, 4, 1)) << "ts rounded down to µs";
  EXPECT_EQ(got[1], make_event(100500002, 239, 179, 0));
  EXPECT_EQ(got[2], make_event(101000000, 0, 0, 1));
}

TEST(RosMessages, CdrLayoutOfAnEventArrayByHand) {
  // Header stamp (10 s, 20 ns), frame "ab" (3 bytes with its NUL, so one byte of padding before
  // height), height 2, width 3, one event (1, 2) at (5 s, 7 ns), ON.
  const Payload bytes = {0x00, 0x01, 0x00, 0x00,                          // CDR little-endian
                         0x0a, 0, 0, 0, 0x14, 0, 0, 0,                    // stamp
                         3, 0, 0, 0, 'a', 'b', 0, /*pad*/ 0,              // frame_id
                         2, 0, 0, 0, 3, 0, 0, 0,                          // height, width
                         1, 0, 0, 0,                                      // one event
                         1, 0, 2, 0, 5, 0, 0, 0, 7, 0, 0, 0, 1};          // x, y, ts, polarity
  EXPECT_EQ(event_array(MessageEncoding::cdr, "ab", {}).size(), 32u);
  const EventArrayMessage m = decode_event_array(bytes, MessageEncoding::cdr, kSource);
  EXPECT_EQ(m.header.stamp_ns, 10000000020);
  EXPECT_EQ(m.header.frame_id, "ab");
  EXPECT_EQ(m.height, 2u);
  EXPECT_EQ(m.width, 3u);
  ASSERT_EQ(m.events.size(), 1u);
  EXPECT_EQ(m.events[0], make_event(5000000, 1, 2, 1));
  MessageBytes built(MessageEncoding::cdr);
  built.header(0, 10, 20, "ab").put<std::uint32_t>(2).put<std::uint32_t>(3).put<std::uint32_t>(1);
  built.put<std::uint16_t>(1).put<std::uint16_t>(2).time(5, 7).put<std::uint8_t>(1);
  EXPECT_EQ(built.payload(), bytes) << "the test's CDR writer follows the same rules";
}

TEST(RosMessages, EventArrayInEveryEncoding) {
  const EventArrayMessage ros1 = decode_event_array(event_array(MessageEncoding::ros1, "dvs", kEvents), MessageEncoding::ros1, kSource);
  EXPECT_EQ(ros1.header.seq, 7u);
  EXPECT_EQ(ros1.header.stamp_ns, 100500000000);
  EXPECT_EQ(ros1.header.frame_id, "dvs");
  EXPECT_EQ(ros1.width, 240u);
  EXPECT_EQ(ros1.height, 180u);
  expect_events(ros1.events);
  // Frame names of every length mod 4: the fields after them are aligned differently each time,
  // and each event's x after the previous polarity byte.
  for (const std::string frame : {"", "a", "ab", "abc", "abcd"}) {
    for (const bool big : {false, true}) {
      const EventArrayMessage cdr =
          decode_event_array(event_array(MessageEncoding::cdr, frame, kEvents, big), MessageEncoding::cdr, kSource, kPropheseeEventArray);
      EXPECT_EQ(cdr.header.frame_id, frame);
      EXPECT_EQ(cdr.width, 240u);
      expect_events(cdr.events);
    }
  }
}

TEST(RosMessages, ImuInUnitsOfImd) {
  for (const MessageEncoding enc : {MessageEncoding::ros1, MessageEncoding::cdr}) {
    MessageBytes m(enc);
    m.header(1, 5, 250000, "imu_link");  // odd-length frame: the doubles after it are 8-aligned
    for (const double q : {0.0, 0.0, 0.0, 1.0}) m.put(q);
    for (int i = 0; i < 9; ++i) m.put(0.01 * i);
    for (const double w : {std::numbers::pi, -std::numbers::pi / 2, 0.5}) m.put(w);
    for (int i = 0; i < 9; ++i) m.put(0.0);
    for (const double a : {9.80665, 0.0, -19.6133}) m.put(a);
    for (int i = 0; i < 9; ++i) m.put(0.0);
    const ImuSample s = decode_imu(m.payload(), enc, kSource);
    EXPECT_EQ(s.t, 5000250);
    EXPECT_FLOAT_EQ(s.gyroscope[0], 180.0f);
    EXPECT_FLOAT_EQ(s.gyroscope[1], -90.0f);
    EXPECT_FLOAT_EQ(s.gyroscope[2], static_cast<float>(0.5 * 180 / std::numbers::pi));
    EXPECT_FLOAT_EQ(s.accelerometer[0], 1.0f);
    EXPECT_FLOAT_EQ(s.accelerometer[2], -2.0f);
  }
}

Payload joint_state(MessageEncoding enc, const std::vector<std::string>& names, const std::vector<double>& q) {
  MessageBytes m(enc);
  m.header(3, 2, 0, "").put<std::uint32_t>(static_cast<std::uint32_t>(names.size()));
  for (const std::string& n : names) m.str(n);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(q.size()));
  for (const double v : q) m.put(v);
  m.put<std::uint32_t>(static_cast<std::uint32_t>(q.size()));  // velocity
  for (const double v : q) m.put(-v);
  m.put<std::uint32_t>(0);  // no effort
  return m.payload();
}

TEST(RosMessages, JointStateNamesAndPositions) {
  for (const MessageEncoding enc : {MessageEncoding::ros1, MessageEncoding::cdr}) {
    // Names of lengths 1, 2 and 5: each following count and the doubles need their padding.
    const JointStateMessage m = decode_joint_state(joint_state(enc, {"a", "bb", "neck1"}, {0.1, -0.2, 3.0}), enc, kSource);
    EXPECT_EQ(m.header.stamp_ns, 2000000000);
    EXPECT_EQ(m.names, (std::vector<std::string>{"a", "bb", "neck1"}));
    EXPECT_EQ(m.position, (std::vector<double>{0.1, -0.2, 3.0}));
  }
  test::expect_format_error([] { decode_joint_state(joint_state(MessageEncoding::cdr, {"a", "b"}, {1.0}), MessageEncoding::cdr, kSource); },
                            kAt + "sensor_msgs/JointState field position: expected 2 positions, one per name, found 1");
}

EventPacketMessage packet_of(const std::string& encoding, const Payload& events, std::uint64_t time_base = 0,
                             MessageEncoding enc = MessageEncoding::cdr, std::int32_t stamp_sec = 1000) {
  static std::vector<Payload> keep;  // the decoded packet views its payload
  MessageBytes m(enc);
  m.header(1, stamp_sec, 0, "cam").put<std::uint32_t>(480).put<std::uint32_t>(640).put<std::uint64_t>(42).put<std::uint64_t>(time_base);
  m.str(encoding).put<std::uint8_t>(0).bytes(events);
  keep.push_back(m.payload());
  const EventPacketMessage p = decode_event_packet(keep.back(), enc, kSource);
  EXPECT_EQ(p.encoding, encoding);
  EXPECT_EQ(p.seq, 42u);
  EXPECT_EQ(p.width, 640u);
  EXPECT_EQ(p.time_base, time_base);
  EXPECT_EQ(p.header.stamp_ns, std::int64_t{stamp_sec} * 1000000000);
  EXPECT_EQ(p.events.size(), events.size());
  return p;
}

template <typename T>
Payload le_words(std::initializer_list<T> words) {
  Payload b;
  for (const T w : words)
    for (std::size_t i = 0; i < sizeof(T); ++i) b.push_back(static_cast<std::uint8_t>(w >> (8 * i)));
  return b;
}

TEST(EventPacketDecoder, Evt3KeepsItsStateAcrossPackets) {
  EventPacketDecoder decoder;
  EventBuffer events;
  std::vector<TriggerEvent> triggers;
  for (const MessageEncoding enc : {MessageEncoding::ros1, MessageEncoding::cdr}) ASSERT_EQ(packet_of("evt3", {}, 0, enc).events.size(), 0u);
  // Before any time: an event, a row and a continued word, all dropped as event_camera_codecs
  // drops them. Then time 0x123456 µs, a continued word (skipped), row 7, event at x 9 ON, a
  // trigger (rising, channel 2).
  decoder.decode(packet_of("evt3", le_words<std::uint16_t>({0x2805, 0x0003, 0x7ABC, 0x8123, 0x6456, 0x7DEF, 0x0007, 0x2809, 0xA201})),
                 kSource, events, triggers);
  // Next packet: vector base x 100 OFF, a 12-bit mask (bits 0 and 11), an 8-bit mask (bit 1),
  // on row 7 still; time-low 0x457.
  decoder.decode(packet_of("evt3", le_words<std::uint16_t>({0x6457, 0x3064, 0x4801, 0x5002})), kSource, events, triggers);
  const std::int64_t t0 = 0x123456, t1 = 0x123457;
  EXPECT_EQ(events, (EventBuffer{make_event(t0, 9, 7, 1), make_event(t1, 100, 7, 0), make_event(t1, 111, 7, 0),
                                 make_event(t1, 113, 7, 0)}));
  ASSERT_EQ(triggers.size(), 1u);
  EXPECT_EQ(triggers[0].t, t0);
  EXPECT_EQ(triggers[0].value, 1);
  EXPECT_EQ(triggers[0].id, 2);
}

TEST(EventPacketDecoder, LibcaerCmpRestartsTimeInEveryPacket) {
  EventPacketDecoder decoder;
  EventBuffer events;
  std::vector<TriggerEvent> triggers;
  const std::uint64_t base = 1744227144732712000;  // ns
  // x 300; time 0x1002 µs; event y 5 ON; vector base y 16 OFF, mask bits 0 and 7.
  decoder.decode(packet_of("libcaer_cmp", le_words<std::uint16_t>({0x212C, 0x0001, 0x1002, 0x3805, 0x4010, 0x5081}), base),
                 kSource, events, triggers);
  // Next packet, 10 ms later: x carries over, time from 0 again; one event y 6 OFF.
  decoder.decode(packet_of("libcaer_cmp", le_words<std::uint16_t>({0x3006}), base + 10000000), kSource, events, triggers);
  const std::int64_t us = 1744227144732712;
  EXPECT_EQ(events, (EventBuffer{make_event(us + 0x1002, 300, 5, 1), make_event(us + 0x1002, 300, 16, 0),
                                 make_event(us + 0x1002, 300, 23, 0), make_event(us + 10000, 300, 6, 0)}));
  EXPECT_TRUE(triggers.empty());
}

TEST(EventPacketDecoder, MonoAndTriggerWords) {
  EventPacketDecoder mono;
  EventBuffer events;
  std::vector<TriggerEvent> triggers;
  // dt 2500 ns at x 639, y 479 ON; dt 999 ns at x 1, y 2 OFF.
  const std::uint64_t on = (1ull << 63) | (479ull << 48) | (639ull << 32) | 2500u;
  const std::uint64_t off = (2ull << 48) | (1ull << 32) | 999u;
  mono.decode(packet_of("mono", le_words<std::uint64_t>({on, off}), 5000000), kSource, events, triggers);
  EXPECT_EQ(events, (EventBuffer{make_event(5002, 639, 479, 1), make_event(5000, 1, 2, 0)}));
  EventPacketDecoder trigger;
  events.clear();
  trigger.decode(packet_of("trigger", le_words<std::uint64_t>({(1ull << 63) | (3ull << 48) | 7000u, 9000u}), 1000000), kSource, events,
                 triggers);
  EXPECT_TRUE(events.empty()) << "triggers are not events";
  ASSERT_EQ(triggers.size(), 2u);
  EXPECT_EQ(triggers[0].t, 1007);
  EXPECT_EQ(triggers[0].value, 1);
  EXPECT_EQ(triggers[0].id, 3);
  EXPECT_EQ(triggers[1].t, 1009);
  EXPECT_EQ(triggers[1].value, 0);
}

TEST(EventPacketDecoder, RefusalsNameTheMessage) {
  EventBuffer events;
  std::vector<TriggerEvent> triggers;
  const std::string at = kAt + "event_camera_msgs/EventPacket field events: ";
  test::expect_format_error([&] { EventPacketDecoder().decode(packet_of("evt21", {}), kSource, events, triggers); },
                            at + "encoding \"evt21\" is not one imd decodes");
  test::expect_format_error([&] { EventPacketDecoder().decode(packet_of("evt3", {1, 2, 3}), kSource, events, triggers); },
                            at + "3 bytes of evt3 (expected whole 16-bit words)");
  test::expect_format_error(
      [&] { EventPacketDecoder().decode(packet_of("evt3", le_words<std::uint16_t>({0x8001, 0x6000, 0x1000})), kSource, events, triggers); },
      at + "evt3 word 2: unknown EVT 3.0 word type 0x1");
  test::expect_format_error(
      [&] { EventPacketDecoder().decode(packet_of("evt3", le_words<std::uint16_t>({0x8100, 0x6000, 0x80F0})), kSource, events, triggers); },
      at + "evt3 word 2: time-high steps back");
  test::expect_format_error([&] { EventPacketDecoder().decode(packet_of("mono", {0, 0, 0, 0}), kSource, events, triggers); },
                            at + "4 bytes of mono (expected whole 64-bit words)");
  EventPacketDecoder decoder;
  decoder.decode(packet_of("evt3", {}), kSource, events, triggers);
  test::expect_format_error([&] { decoder.decode(packet_of("mono", {}), kSource, events, triggers); },
                            at + "encoding \"mono\" after packets of \"evt3\"");
}

// Every message cut short anywhere is refused with the file, the message's offset and a field.
TEST(RosMessages, EveryTruncationIsRefused) {
  const auto imu = [](MessageEncoding enc) {
    MessageBytes m(enc);
    m.header(0, 1, 2, "x");
    for (int i = 0; i < 4 + 9 + 3 + 9 + 3 + 9; ++i) m.put(1.0);
    return m.payload();
  };
  for (const MessageEncoding enc : {MessageEncoding::ros1, MessageEncoding::cdr}) {
    MessageBytes packet(enc);
    packet.header(1, 2, 3, "cam").put<std::uint32_t>(480).put<std::uint32_t>(640).put<std::uint64_t>(1).put<std::uint64_t>(0);
    packet.str("evt3").put<std::uint8_t>(0).bytes({1, 2, 3, 4});
    const std::pair<Payload, std::function<void(std::span<const std::uint8_t>)>> cases[] = {
        {event_array(enc, "dvs", kEvents), [&](auto p) { decode_event_array(p, enc, kSource); }},
        {imu(enc), [&](auto p) { decode_imu(p, enc, kSource); }},
        {joint_state(enc, {"j1", "j2"}, {1, 2}), [&](auto p) { decode_joint_state(p, enc, kSource); }},
        {packet.payload(), [&](auto p) { decode_event_packet(p, enc, kSource); }},
    };
    for (const auto& [payload, decode] : cases) {
      ASSERT_NO_THROW(decode(payload));
      for (std::size_t n = 0; n < payload.size(); ++n) {
        try {
          decode(std::span(payload.data(), n));
          ADD_FAILURE() << "a payload cut to " << n << " of " << payload.size() << " bytes was accepted";
        } catch (const FormatError& e) {
          const std::string what = e.what();
          EXPECT_EQ(what.rfind(kAt, 0), 0u) << what;
          EXPECT_NE(what.find(" field "), std::string::npos) << what;
        }
      }
    }
  }
}

TEST(RosMessages, CorruptLengthsAndValuesAreRefused) {
  const MessageEncoding ros1 = MessageEncoding::ros1, cdr = MessageEncoding::cdr;
  // A count of 2^32 - 1 events in a message of a few bytes: refused before any allocation.
  MessageBytes huge(ros1);
  huge.header(0, 1, 2, "").put<std::uint32_t>(1).put<std::uint32_t>(1).put<std::uint32_t>(0xFFFFFFFFu);
  test::expect_format_error([&] { decode_event_array(huge.payload(), ros1, kSource); },
                            kAt + "dvs_msgs/EventArray field events: expected 4294967295 elements of at least 13 bytes, 0 bytes left");
  // A frame_id longer than the message.
  MessageBytes long_string(cdr);
  long_string.time(1, 2).put<std::uint32_t>(1000);
  test::expect_format_error([&] { decode_event_array(long_string.payload(), cdr, kSource); },
                            kAt + "dvs_msgs/EventArray field header.frame_id: expected 1000 more bytes, 0 left in the message of 16");
  // A CDR string without its NUL.
  Payload no_nul = event_array(cdr, "ab", {});
  no_nul[18] = 'c';  // the NUL after "ab"
  test::expect_format_error([&] { decode_event_array(no_nul, cdr, kSource); },
                            kAt + "dvs_msgs/EventArray field header.frame_id: expected a CDR string ending in its NUL");
  // An events array whose bytes run past the end.
  MessageBytes packet(cdr);
  packet.header(1, 2, 3, "").put<std::uint32_t>(1).put<std::uint32_t>(1).put<std::uint64_t>(1).put<std::uint64_t>(0);
  packet.str("evt3").put<std::uint8_t>(0).put<std::uint32_t>(64).put<std::uint32_t>(0);
  test::expect_format_error([&] { decode_event_packet(packet.payload(), cdr, kSource); },
                            kAt + "event_camera_msgs/EventPacket field events: expected 64 elements of at least 1 bytes, 4 bytes left");
  // Encapsulations other than plain CDR, and nanoseconds past a second.
  Payload pl_cdr = event_array(cdr, "", kEvents);
  pl_cdr[1] = 0x03;
  test::expect_format_error([&] { decode_event_array(pl_cdr, cdr, kSource); },
                            kAt + "dvs_msgs/EventArray field encapsulation header: expected plain CDR");
  test::expect_format_error([&] { decode_event_array(Payload{0, 1}, cdr, kSource); },
                            kAt + "dvs_msgs/EventArray field encapsulation header: expected 4 bytes");
  MessageBytes late(ros1);
  late.header(0, 1, 1000000000, "");
  test::expect_format_error([&] { decode_event_array(late.payload(), ros1, kSource); },
                            kAt + "dvs_msgs/EventArray field header.stamp: expected nanoseconds below 1e9, found 1000000000");
  // A gyroscope value that is not a number (an orientation of NaN, unused, is let through).
  MessageBytes nan_imu(cdr);
  nan_imu.header(0, 1, 2, "");
  for (int i = 0; i < 4; ++i) nan_imu.put(std::nan(""));
  for (int i = 0; i < 9; ++i) nan_imu.put(0.0);
  nan_imu.put(std::nan(""));
  for (int i = 0; i < 9 + 3 + 9 + 2; ++i) nan_imu.put(0.0);
  test::expect_format_error([&] { decode_imu(nan_imu.payload(), cdr, kSource); },
                            kAt + "sensor_msgs/Imu field angular_velocity: expected a finite number");
}

}  // namespace
}  // namespace imd
