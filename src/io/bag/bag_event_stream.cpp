#include "io/bag/bag_event_stream.hpp"

#include "io/bag/bag_topic_choice.hpp"
#include "io/format_error.hpp"

namespace imd {

BagEventStream::BagEventStream(const std::string& path, const std::string& topic, std::optional<SensorGeometry> geometry,
                               std::int64_t reorder_window_us)
    : reader_(open_bag(path)), geometry_given_(geometry.has_value()) {
  const std::size_t index = choose_topic(*reader_, topic, kEventMessageTypes, "events");
  topic_ = reader_->topics()[index];
  packets_ = topic_.type == kEventPacket;
  reader_->select_topics(std::span<const std::size_t>(&index, 1));
  SensorGeometry size;
  if (!next_message(first_events_, first_offset_, size))
    throw FormatError::in_file(path, "topic " + topic_.name + " has no messages");
  if (geometry) size = *geometry;
  if (size.width == 0 || size.height == 0)
    throw FormatError::at_byte(path, first_offset_, topic_.type + " gives no sensor size (width " + std::to_string(size.width) +
                                                        ", height " + std::to_string(size.height) + "): give the geometry");
  info_.path = path;
  info_.format = "bag";
  info_.geometry = size;
  validator_ = EventValidator(path, size, reorder_window_us);
}

bool BagEventStream::next_message(EventBuffer& events, std::uint64_t& offset, SensorGeometry& size) {
  BagMessage m;
  if (!reader_->next(m)) return false;
  const MessageSource source{reader_->path(), m.file_offset};
  offset = m.file_offset;
  if (!packets_) {
    EventArrayMessage a = decode_event_array(m.data, topic_.encoding, source, topic_.type);
    size = {a.width, a.height};
    events = std::move(a.events);
    return true;
  }
  const EventPacketMessage p = decode_event_packet(m.data, topic_.encoding, source);
  size = {p.width, p.height};
  triggers_.clear();
  decoder_.decode(p, source, events, triggers_);
  triggers_seen_ += triggers_.size();
  if (!clock_offset_us_ && !events.empty()) clock_offset_us_ = ros_time_us(p.header.stamp_ns) - events.front().t;
  for (Event& e : events) e.t += *clock_offset_us_;
  return true;
}

bool BagEventStream::decode_more(EventBuffer& out) {
  std::uint64_t offset = first_offset_;
  if (first_pending_) {
    first_pending_ = false;
    out.swap(first_events_);
  } else {
    SensorGeometry size;
    if (!next_message(out, offset, size)) return false;
    if (!geometry_given_ && !(size == info_.geometry))
      throw FormatError::at_byte(info_.path, offset, topic_.type + " says the sensor is " + size.to_string() +
                                                         ", earlier messages " + info_.geometry.to_string());
  }
  for (const Event& e : out) validator_.check_at_byte(e, offset);
  return true;
}

}  // namespace imd
