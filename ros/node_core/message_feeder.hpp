#pragma once
// Serialised ROS messages (the bytes and the type's name) decoded by imd's own decoders
// (io/bag/ros_messages.hpp, the ones `imd` reads bags with) into a LiveLabeller: the input half
// of LiveNodeCore. Events: dvs_msgs/EventArray, prophesee_event_msgs/EventArray,
// event_camera_msgs/EventPacket; motion: sensor_msgs/Imu, sensor_msgs/JointState.
//
// Clocks, as imd puts a bag on one (io/bag/bag_event_stream.hpp): an EventArray's events at
// their own ts, an EventPacket's at the sensor's clock plus one offset fixed by the stream's
// first packet with events (its header.stamp minus its first event's sensor time), motion at
// its header.stamp; all in µs of ROS time, rounded down. Joint positions are converted to
// degrees as imd's bag reader does, in the order of the first message's names.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/bag/event_packet_decoder.hpp"
#include "io/bag/ros_messages.hpp"
#include "live/live_labeller.hpp"
#include "node_core/live_node_core.hpp"

namespace imd {

// Decodes serialised messages and feeds a LiveLabeller, keeping each topic's decoding state.
class MessageFeeder {
 public:
  // `geometry`: the sensor's size where the event messages leave width and height at 0.
  MessageFeeder(LiveLabeller& labeller, std::optional<SensorGeometry> geometry);
  // One message of type `type` ("pkg/Type", or ROS 2's "pkg/msg/Type") from `topic` (named in
  // errors). Appends what the labeller decides to `out`. Bad bytes throw FormatError naming
  // the topic and message; a message the labeller refuses is dropped, with `error()` set.
  FeedResult feed(const std::string& type, std::span<const std::uint8_t> payload, MessageEncoding encoding, const std::string& topic,
                  LiveOutput& out, LiveLabeller::Clock::time_point arrival = LiveLabeller::Clock::now());
  const std::string& error() const { return error_; }  // why the last message was dropped
  std::uint64_t messages() const { return messages_; }  // messages fed so far

 private:
  FeedResult events(EventBuffer& events, SensorGeometry size, LiveOutput& out, LiveLabeller::Clock::time_point arrival);
  FeedResult motion_time(std::int64_t t, std::int64_t newest, LiveOutput& out);
  JointSample joints(const JointStateMessage& m, const MessageSource& source);

  LiveLabeller& labeller_;
  std::optional<SensorGeometry> geometry_;
  EventPacketDecoder packets_;
  std::optional<std::int64_t> packet_clock_offset_us_;  // ROS time minus sensor time
  std::vector<TriggerEvent> triggers_;
  EventBuffer buffer_;
  std::vector<std::string> joint_names_;  // the first JointState's, the order of a sample's angles
  std::size_t joint_count_ = 0;
  std::string error_;
  std::uint64_t messages_ = 0;
};

}  // namespace imd
