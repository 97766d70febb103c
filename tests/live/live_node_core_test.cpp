// The ROS node's middleware-free core on ROS 2's encoding: a 1 s simulated recording serialised
// here as CDR (the bytes laid out by hand from the CDR rules: a 4-byte encapsulation header,
// fields aligned to their size from the byte after it), as dvs_msgs/EventArray packets, then
// as event_camera_msgs/EventPacket packets in the "mono" encoding (64-bit words: dt ns, x, y,
// polarity), with sensor_msgs/JointState in radians and the joints' order changing from message
// to message. The published payloads (the PointCloud2's points, the objects table) must decode
// to exactly what a LiveLabeller fed the same events and degrees directly gives. A bag played
// again starts a new stream; bad messages are dropped, saying why.

#include "node_core/live_node_core.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "io/event_files.hpp"
#include "io/proprioception_logs.hpp"
#include "live/live_labeller.hpp"
#include "live/live_test_recordings.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// Serialises in CDR, little-endian.
class Cdr {
 public:
  Cdr() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  template <typename T>
  void put(T v) {
    while ((bytes_.size() - 4) % sizeof(T)) bytes_.push_back(0);
    std::uint8_t b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    bytes_.insert(bytes_.end(), b, b + sizeof(T));
  }
  void string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void time(std::int64_t t_us) {  // builtin_interfaces/Time
    put<std::int32_t>(static_cast<std::int32_t>(t_us / 1'000'000));
    put<std::uint32_t>(static_cast<std::uint32_t>(t_us % 1'000'000) * 1000u);
  }
  void header(std::int64_t t_us) {
    time(t_us);
    string("camera");
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

std::vector<std::uint8_t> event_array(EventSpan events, SensorGeometry g) {
  Cdr c;
  c.header(events.back().t);
  c.put<std::uint32_t>(g.height);
  c.put<std::uint32_t>(g.width);
  c.put<std::uint32_t>(static_cast<std::uint32_t>(events.size()));
  for (const Event& e : events) {
    c.put<std::uint16_t>(e.x);
    c.put<std::uint16_t>(e.y);
    c.time(e.t);
    c.put<std::uint8_t>(e.p);
  }
  return c.bytes();
}

// "mono" words on a packet's time base (ns): dt bits 31-0, x 47-32, y 62-48, polarity bit 63.
std::vector<std::uint8_t> event_packet(EventSpan events, SensorGeometry g, std::uint64_t seq) {
  Cdr c;
  const std::int64_t base_us = events.front().t;
  c.header(base_us);
  c.put<std::uint32_t>(g.height);
  c.put<std::uint32_t>(g.width);
  c.put<std::uint64_t>(seq);
  c.put<std::uint64_t>(static_cast<std::uint64_t>(base_us) * 1000u);
  c.string("mono");
  c.put<std::uint8_t>(0);  // is_bigendian
  c.put<std::uint32_t>(static_cast<std::uint32_t>(events.size() * 8));
  for (const Event& e : events) {
    const std::uint64_t dt = static_cast<std::uint64_t>(e.t - base_us) * 1000u;
    c.put<std::uint64_t>(dt | std::uint64_t{e.x} << 32 | std::uint64_t{e.y} << 48 | std::uint64_t{e.p} << 63);
  }
  return c.bytes();
}

constexpr const char* kJointNames[] = {"a", "b", "c", "d", "e", "f"};

// In radians, the joints listed rotated by `rotation`.
std::vector<std::uint8_t> joint_state(const JointSample& s, std::size_t rotation) {
  Cdr c;
  c.header(s.t);
  const std::size_t n = s.q.size();
  c.put<std::uint32_t>(static_cast<std::uint32_t>(n));
  for (std::size_t j = 0; j < n; ++j) c.string(kJointNames[(j + rotation) % n]);
  c.put<std::uint32_t>(static_cast<std::uint32_t>(n));
  for (std::size_t j = 0; j < n; ++j) c.put<double>(s.q[(j + rotation) % n] * std::numbers::pi / 180);
  c.put<std::uint32_t>(0);  // velocity
  c.put<std::uint32_t>(0);  // effort
  return c.bytes();
}

// The published points and object rows, decoded from their documented layouts.
struct Published {
  std::vector<IndependentEvent> events;
  std::vector<double> objects;
  void add(const NodeOutput& o) {
    ASSERT_EQ(o.point_data.size(), o.points * kIndependentEventPointStep);
    for (std::uint32_t i = 0; i < o.points; ++i) {
      const std::uint8_t* p = o.point_data.data() + i * kIndependentEventPointStep;
      double t = 0;
      IndependentEvent e;
      std::memcpy(&t, p, 8);
      std::memcpy(&e.x, p + 8, 2);
      std::memcpy(&e.y, p + 10, 2);
      std::memcpy(&e.distance, p + 12, 4);
      std::memcpy(&e.object, p + 16, 4);
      e.p = p[20];
      e.t = o.stamp_us + std::llround(t * 1e6);
      events.push_back(e);
    }
    ASSERT_EQ(o.objects.size(), o.object_rows * kObjectColumns.size());
    objects.insert(objects.end(), o.objects.begin(), o.objects.end());
  }
};

class LiveNodeCoreTest : public test::LiveTestRecordings {};

ParameterLookup parameters(const std::map<std::string, std::string>& values) {
  return [values](const std::string& name) -> std::optional<std::string> {
    const auto it = values.find(name);
    return it == values.end() ? std::nullopt : std::optional(it->second);
  };
}

TEST_F(LiveNodeCoreTest, PublishesWhatTheLabellerDecidesFromCdrEventArraysAndEventPackets) {
  auto reader = open_event_reader(recording() + "/events.imdev");
  const SensorGeometry g = reader->info().geometry;
  const EventBuffer events = test::read_all(*reader);
  const std::vector<JointSample> joints = read_joint_log(recording() + "/joints.txt");
  // The reference: a LiveLabeller fed the events and the degrees the node reads (the radians
  // times 180/pi, as imd converts them), every sample before the events after it.
  LiveLabeller direct(parse_live_settings({"--model", dir_->file("model")}));
  LiveOutput direct_out;
  std::vector<IndependentEvent> expected;
  std::vector<ObjectTrack> expected_rows;
  const auto keep = [&] {
    expected.insert(expected.end(), direct_out.independent.begin(), direct_out.independent.end());
    expected_rows.insert(expected_rows.end(), direct_out.objects.begin(), direct_out.objects.end());
    direct_out.clear();
  };
  std::size_t next_joint = 0;
  const auto degrees = [](const JointSample& s) {
    JointSample d{s.t, {}};
    for (const double q : s.q) d.q.push_back(q * std::numbers::pi / 180 * (180.0 / std::numbers::pi));
    return d;
  };
  for (std::size_t i = 0; i < events.size(); i += 500) {
    const std::size_t n = std::min<std::size_t>(500, events.size() - i);
    while (next_joint < joints.size() && joints[next_joint].t < events[i + n - 1].t) direct.add_joints(degrees(joints[next_joint++]), direct_out);
    direct.add_events(EventSpan(events).subspan(i, n), g, direct_out);
    keep();
  }
  for (; next_joint < joints.size(); ++next_joint) direct.add_joints(degrees(joints[next_joint]), direct_out);
  direct.finish(direct_out);
  keep();
  ASSERT_GT(expected.size(), 1000u);
  std::vector<double> expected_table;
  for (const ObjectTrack& o : expected_rows)
    for (const double v : {double(o.t), double(o.id), double(int(o.state)), double(o.x_min), double(o.y_min), double(o.x_max), double(o.y_max),
                           double(o.cx), double(o.cy), double(o.vx), double(o.vy), double(o.events), double(o.confidence)})
      expected_table.push_back(v);

  for (const char* type : {"dvs_msgs/msg/EventArray", "event_camera_msgs/msg/EventPacket"}) {
    LiveNodeCore core(parameters({{"model", dir_->file("model")}, {"velocity", "encoders"}}));
    EXPECT_EQ(core.input_topics(), (std::vector<std::string>{"events", "joint_states"}));
    Published published;
    NodeOutput out;
    next_joint = 0;
    std::uint64_t seq = 0;
    for (std::size_t i = 0; i < events.size(); i += 500) {
      const std::size_t n = std::min<std::size_t>(500, events.size() - i);
      // Each joint sample after the events it covers: they wait for it.
      const auto packet = std::string(type).find("EventArray") != std::string::npos ? event_array(EventSpan(events).subspan(i, n), g)
                                                                                        : event_packet(EventSpan(events).subspan(i, n), g, seq++);
      ASSERT_EQ(core.feed(type, packet.data(), packet.size(), true, "/events", out), FeedResult::used) << core.error();
      published.add(out);
      while (next_joint < joints.size() && joints[next_joint].t < events[i + n - 1].t) {
        const auto m = joint_state(joints[next_joint], next_joint % 6);
        ASSERT_EQ(core.feed("sensor_msgs/msg/JointState", m.data(), m.size(), true, "/joint_states", out), FeedResult::used) << core.error();
        published.add(out);
        ++next_joint;
      }
    }
    for (; next_joint < joints.size(); ++next_joint) {
      const auto m = joint_state(joints[next_joint], next_joint % 6);
      ASSERT_EQ(core.feed("sensor_msgs/msg/JointState", m.data(), m.size(), true, "/joint_states", out), FeedResult::used) << core.error();
      published.add(out);
    }
    EXPECT_TRUE(core.pending());
    core.finish(out);
    published.add(out);
    EXPECT_FALSE(core.pending());
    ASSERT_EQ(published.events.size(), expected.size()) << type;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(published.events[i].t, expected[i].t) << type << " " << i;
      ASSERT_EQ(published.events[i].x, expected[i].x) << i;
      ASSERT_EQ(published.events[i].y, expected[i].y) << i;
      ASSERT_EQ(published.events[i].p, expected[i].p) << i;
      ASSERT_EQ(published.events[i].object, expected[i].object) << i;
      ASSERT_EQ(std::bit_cast<std::uint32_t>(published.events[i].distance), std::bit_cast<std::uint32_t>(expected[i].distance)) << i;
    }
    EXPECT_EQ(published.objects, expected_table) << type;
    const NodeStatus s = core.status();
    EXPECT_FALSE(s.warning) << s.message;
  }
}

TEST_F(LiveNodeCoreTest, StartsAgainWhenTimeGoesBackAndDropsBadMessages) {
  LiveNodeCore core(parameters({{"model", dir_->file("model")}, {"max_wait", "0"}, {"flush_after", "0.5"}}));
  EXPECT_EQ(core.input_topics(), (std::vector<std::string>{"events", "joint_states", "imu"}));
  const SensorGeometry g{304, 240};
  NodeOutput out;
  const auto feed_events = [&](const EventBuffer& e) {
    const auto m = event_array(e, g);
    return core.feed("dvs_msgs/EventArray", m.data(), m.size(), true, "/events", out);
  };
  EXPECT_EQ(feed_events({make_event(5'000'000, 1, 1, 1), make_event(5'000'100, 2, 1, 1)}), FeedResult::used);
  // A little back: out of order, dropped; more than a second back: a new stream.
  EXPECT_EQ(feed_events({make_event(4'999'000, 1, 1, 1)}), FeedResult::dropped);
  EXPECT_NE(core.error().find("time order"), std::string::npos) << core.error();
  EXPECT_EQ(feed_events({make_event(1'000, 1, 1, 1)}), FeedResult::restarted);
  const auto values = [&] {
    std::map<std::string, double> v;
    for (const auto& [key, value] : core.status().values) v[key] = value;
    return v;
  };
  EXPECT_EQ(values()["streams_finished"], 1);
  EXPECT_EQ(values()["restarts"], 1);
  // A sensor size of 0 with no width and height configured; a truncated message; an unknown type.
  EXPECT_EQ(feed_events({make_event(2'000, 1, 1, 1)}), FeedResult::used);
  const auto sizeless = event_array(EventBuffer{make_event(3'000, 1, 1, 1)}, SensorGeometry{0, 0});
  EXPECT_EQ(core.feed("dvs_msgs/EventArray", sizeless.data(), sizeless.size(), true, "/events", out), FeedResult::dropped);
  EXPECT_NE(core.error().find("no sensor size"), std::string::npos) << core.error();
  const auto whole = event_array(EventBuffer{make_event(3'000, 1, 1, 1)}, g);
  EXPECT_EQ(core.feed("dvs_msgs/EventArray", whole.data(), whole.size() - 3, true, "/events", out), FeedResult::dropped);
  EXPECT_NE(core.error().find("/events message"), std::string::npos) << core.error();
  EXPECT_EQ(core.feed("std_msgs/String", whole.data(), whole.size(), true, "/events", out), FeedResult::unknown_type);
  // A joint state with the wrong number of joints for the model (6): dropped.
  const auto three = joint_state(JointSample{10'000, {1, 2, 3}}, 0);
  EXPECT_EQ(core.feed("sensor_msgs/JointState", three.data(), three.size(), true, "/joint_states", out), FeedResult::dropped);
  EXPECT_NE(core.error().find("takes 6"), std::string::npos) << core.error();
  EXPECT_TRUE(core.status().warning);
  EXPECT_EQ(values()["messages_dropped"], 5);
  // Idle past flush_after: the stream is due to be finished.
  EXPECT_TRUE(core.pending());
  EXPECT_FALSE(core.flush_due(LiveNodeCore::Clock::now()));
  EXPECT_TRUE(core.flush_due(LiveNodeCore::Clock::now() + std::chrono::seconds(1)));
  // Parameters: a bad one, an unknown imd run option.
  EXPECT_THROW(LiveNodeCore(parameters({{"model", dir_->file("model")}, {"width", "304"}})), std::invalid_argument);
  EXPECT_THROW(LiveNodeCore(parameters({{"model", dir_->file("model")}, {"options", "--no-such-option 1"}})), std::invalid_argument);
}

}  // namespace
}  // namespace imd
