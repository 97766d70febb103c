#pragma once
// The events of one topic of a ROS bag as an EventStream, one message at a time. The topic is
// dvs_msgs/EventArray, prophesee_event_msgs/EventArray or event_camera_msgs/EventPacket; the
// events come out in µs of ROS time, the clock of the bag's IMU and joint topics:
//   EventArray:  each event's own ts.
//   EventPacket: the sensor's clock (io/bag/event_packet_decoder.hpp) plus one constant offset
//                for the topic, the first packet with events' header.stamp minus its first
//                event's sensor time, so the events keep the sensor's spacing and order.
// The sensor's size comes from the first message's width and height, or the caller.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "io/bag/bag_reader.hpp"
#include "io/bag/event_packet_decoder.hpp"
#include "io/decoding_stream.hpp"
#include "io/event_validator.hpp"

namespace imd {

// The event message types, for topic choice (io/bag/bag_topic_choice.hpp).
inline constexpr const char* kEventMessageTypes[] = {kDvsEventArray, kPropheseeEventArray, kEventPacket};

class BagEventStream : public DecodingStream {
 public:
  // `topic` empty: the bag's only topic of an event type. Throws FormatError naming the bag
  // when the topic cannot be chosen, has no messages, or gives no sensor size and `geometry`
  // is not given.
  // `reorder_window_us`: how far back in time an event may be (io/event_validator.hpp); 0 strict.
  BagEventStream(const std::string& path, const std::string& topic, std::optional<SensorGeometry> geometry,
                 std::int64_t reorder_window_us = 0);

  double fraction_done() const override { return reader_->fraction_done(); }
  // The topic read, as the bag lists it.
  const BagTopic& topic() const { return topic_; }
  // ROS time minus sensor time, in µs, of an EventPacket topic (0 for EventArray topics): an
  // event's sensor time is its t minus this. Known once the first packet with events is read.
  std::int64_t clock_offset_us() const { return clock_offset_us_.value_or(0); }
  // The trigger edges decoded so far (EventPacket topics); they are not among the events.
  std::uint64_t triggers_seen() const { return triggers_seen_; }

 protected:
  bool decode_more(EventBuffer& out) override;

 private:
  // The next message's events, in ROS time, into `events`; false at the end of the topic.
  bool next_message(EventBuffer& events, std::uint64_t& offset, SensorGeometry& size);

  std::unique_ptr<BagReader> reader_;
  BagTopic topic_;
  bool packets_ = false;  // an EventPacket topic
  EventPacketDecoder decoder_;
  std::vector<TriggerEvent> triggers_;
  std::uint64_t triggers_seen_ = 0;
  std::optional<std::int64_t> clock_offset_us_;
  bool geometry_given_ = false;
  EventValidator validator_;
  EventBuffer first_events_;  // the first message's, read to learn the sensor size
  std::uint64_t first_offset_ = 0;
  bool first_pending_ = true;
};

}  // namespace imd
