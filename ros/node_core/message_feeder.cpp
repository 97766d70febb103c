#include "node_core/message_feeder.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "io/format_error.hpp"

namespace imd {

namespace {

// A time this far back of the stream's newest means the source started again (a bag replayed).
constexpr std::int64_t kRestartUs = 1'000'000;

// "pkg/msg/Type" (ROS 2) as "pkg/Type".
std::string ros1_type_name(const std::string& type) {
  const auto slash = type.find("/msg/");
  return slash == std::string::npos ? type : type.substr(0, slash) + "/" + type.substr(slash + 5);
}

}  // namespace

MessageFeeder::MessageFeeder(LiveLabeller& labeller, std::optional<SensorGeometry> geometry) : labeller_(labeller), geometry_(geometry) {}

FeedResult MessageFeeder::feed(const std::string& type_name, std::span<const std::uint8_t> payload, MessageEncoding encoding,
                               const std::string& topic, LiveOutput& out, LiveLabeller::Clock::time_point arrival) {
  const std::string type = ros1_type_name(type_name);
  // Errors name the topic and the message's number on it (a live message has no file offset).
  const MessageSource source{topic + " message " + std::to_string(messages_ + 1), 0};
  error_.clear();
  if (type == kDvsEventArray || type == kPropheseeEventArray) {
    ++messages_;
    EventArrayMessage m = decode_event_array(payload, encoding, source, type);
    return events(m.events, {m.width, m.height}, out, arrival);
  }
  if (type == kEventPacket) {
    ++messages_;
    const EventPacketMessage m = decode_event_packet(payload, encoding, source);
    const std::int64_t stamp_us = ros_time_us(m.header.stamp_ns);
    // A replayed source's sensor clock starts again too: a new decoder and clock offset.
    FeedResult result = FeedResult::used;
    if (const auto newest = labeller_.stream_event_us(); newest && stamp_us < *newest - kRestartUs) {
      labeller_.finish(out);
      packets_ = EventPacketDecoder();
      packet_clock_offset_us_.reset();
      result = FeedResult::restarted;
    }
    buffer_.clear();
    triggers_.clear();
    packets_.decode(m, source, buffer_, triggers_);
    if (!packet_clock_offset_us_ && !buffer_.empty()) packet_clock_offset_us_ = stamp_us - buffer_.front().t;
    for (Event& e : buffer_) e.t += *packet_clock_offset_us_;
    const FeedResult r = events(buffer_, {m.width, m.height}, out, arrival);
    return r == FeedResult::used ? result : r;
  }
  if (type == kImu) {
    ++messages_;
    const ImuSample s = decode_imu(payload, encoding, source);
    const FeedResult r = motion_time(s.t, labeller_.stream_motion_us().value_or(s.t - 1), out);
    if (r == FeedResult::dropped) return r;
    try {
      labeller_.add_imu(s, out);
    } catch (const std::invalid_argument& e) {
      error_ = e.what();
      return FeedResult::dropped;
    }
    return r;
  }
  if (type == kJointState) {
    ++messages_;
    const JointSample s = joints(decode_joint_state(payload, encoding, source), source);
    const FeedResult r = motion_time(s.t, labeller_.stream_motion_us().value_or(s.t - 1), out);
    if (r == FeedResult::dropped) return r;
    try {
      labeller_.add_joints(s, out);
    } catch (const std::invalid_argument& e) {
      error_ = e.what();
      return FeedResult::dropped;
    }
    return r;
  }
  return FeedResult::unknown_type;
}

FeedResult MessageFeeder::events(EventBuffer& events, SensorGeometry size, LiveOutput& out, LiveLabeller::Clock::time_point arrival) {
  if (size.width == 0 || size.height == 0) {
    if (!geometry_) {
      error_ = "the message gives no sensor size (width and height 0) and none was configured";
      return FeedResult::dropped;
    }
    size = *geometry_;
  } else if (geometry_) {
    size = *geometry_;  // the configured size wins, as imd's --geometry does
  }
  if (events.empty()) return FeedResult::used;
  FeedResult result = FeedResult::used;
  if (const auto newest = labeller_.stream_event_us(); newest && events.front().t < *newest - kRestartUs) {
    labeller_.finish(out);
    result = FeedResult::restarted;
  }
  try {
    labeller_.add_events(events, size, out, arrival);
  } catch (const std::invalid_argument& e) {
    error_ = e.what();
    return FeedResult::dropped;
  }
  return result;
}

FeedResult MessageFeeder::motion_time(std::int64_t t, std::int64_t newest, LiveOutput& out) {
  if (t < newest - kRestartUs) {
    labeller_.finish(out);
    joint_names_.clear();
    joint_count_ = 0;
    return FeedResult::restarted;
  }
  if (t <= newest) {
    error_ = "a motion sample at " + std::to_string(t) + " µs does not follow the last one, at " + std::to_string(newest) + " µs";
    return FeedResult::dropped;
  }
  return FeedResult::used;
}

// As imd's bag reader (io/bag/bag_motion_logs.cpp): the first message's names fix the order,
// later messages may list them in another; positions rad -> degrees.
JointSample MessageFeeder::joints(const JointStateMessage& m, const MessageSource& source) {
  constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
  const auto fail = [&](const std::string& what) {
    throw FormatError::at_byte(source.path, source.offset, std::string(kJointState) + " field name: " + what);
  };
  if (joint_count_ == 0) {
    if (m.position.empty()) fail("no positions (expected at least one joint)");
    joint_names_ = m.names;
    joint_count_ = m.position.size();
  }
  if (m.position.size() != joint_count_ || m.names.size() != joint_names_.size())
    fail(std::to_string(m.position.size()) + " joints named " + std::to_string(m.names.size()) + " times, the first message " +
         std::to_string(joint_count_) + " named " + std::to_string(joint_names_.size()) + " times");
  JointSample s;
  s.t = ros_time_us(m.header.stamp_ns);
  s.q.reserve(joint_count_);
  for (std::size_t j = 0; j < joint_count_; ++j) {
    std::size_t column = j;
    if (!joint_names_.empty()) {
      const auto it = std::find(m.names.begin(), m.names.end(), joint_names_[j]);
      if (it == m.names.end()) fail("no joint \"" + joint_names_[j] + "\" (the first message's joints are expected in every one)");
      column = static_cast<std::size_t>(it - m.names.begin());
    }
    s.q.push_back(m.position[column] * kDegreesPerRadian);
  }
  return s;
}

}  // namespace imd
