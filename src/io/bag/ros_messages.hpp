#pragma once
// Decoders of the serialised ROS messages imd reads from bags, in both of ROS's encodings:
//   ROS 1: packed little-endian fields; a string or a variable-length array is a uint32 count,
//          then its elements; Header = uint32 seq, time stamp (uint32 sec, uint32 nsec),
//          string frame_id.
//   CDR (ROS 2): a 4-byte encapsulation header (0x00 0x01 little-endian, 0x00 0x00 big-endian),
//          then each field aligned to its own size (at most 8), counted from the byte after that
//          header; a string's count includes its NUL; Header = builtin_interfaces/Time
//          (int32 sec, uint32 nanosec), string frame_id.
// Every count and length is checked against the bytes that remain: bad payloads throw
// FormatError naming the file, the message's byte offset in it, the message type and field.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "events/event.hpp"
#include "events/proprioception.hpp"
#include "io/bag/bag_reader.hpp"

namespace imd {

// Where a payload came from, for error messages: "PATH: byte OFFSET: TYPE field F: ...".
struct MessageSource {
  std::string path;          // the bag
  std::uint64_t offset = 0;  // the message's byte offset in the bag (BagMessage::file_offset)
};

// std_msgs/Header.
struct RosHeader {
  std::uint32_t seq = 0;       // ROS 1 only (0 in CDR)
  std::int64_t stamp_ns = 0;   // header.stamp as nanoseconds of ROS time
  std::string frame_id;
};

// dvs_msgs/EventArray or prophesee_event_msgs/EventArray: events with their own ROS time stamps.
struct EventArrayMessage {
  RosHeader header;
  std::uint32_t height = 0;  // pixels (0 where the driver leaves it unset)
  std::uint32_t width = 0;   // pixels
  EventBuffer events;        // t = the event's ts in µs of ROS time (rounded down); p = polarity
};

// event_camera_msgs/EventPacket: the sensor's own words, to be decoded by EventPacketDecoder.
struct EventPacketMessage {
  RosHeader header;
  std::uint32_t height = 0;     // pixels
  std::uint32_t width = 0;      // pixels
  std::uint64_t seq = 0;        // the driver's packet counter
  std::uint64_t time_base = 0;  // ns; what it means depends on the encoding
  std::string encoding;         // "evt3", "libcaer_cmp", "mono", "trigger", ...
  bool is_bigendian = false;    // the words' byte order
  std::span<const std::uint8_t> events;  // a view into the payload passed to the decoder
};

// sensor_msgs/JointState: names and positions as published.
struct JointStateMessage {
  RosHeader header;
  std::vector<std::string> names;
  std::vector<double> position;  // rad (or m for a prismatic joint), in the order of `names`
};

// The message types by name ("pkg/Type"), as BagTopic::type gives them.
inline constexpr const char* kDvsEventArray = "dvs_msgs/EventArray";
inline constexpr const char* kPropheseeEventArray = "prophesee_event_msgs/EventArray";
inline constexpr const char* kEventPacket = "event_camera_msgs/EventPacket";
inline constexpr const char* kImu = "sensor_msgs/Imu";
inline constexpr const char* kJointState = "sensor_msgs/JointState";

// Both EventArray types (the same layout); `type` names the message in errors.
EventArrayMessage decode_event_array(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                     const MessageSource& source, const std::string& type = kDvsEventArray);
// The packet's fields; its `events` view stays valid as long as `payload` does.
EventPacketMessage decode_event_packet(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                       const MessageSource& source);
// sensor_msgs/Imu as imd's sample: t = header.stamp in µs (rounded down), angular_velocity
// rad/s → gyroscope °/s, linear_acceleration m/s² → accelerometer g (standard gravity
// 9.80665 m/s²); temperature and magnetometer 0. A non-finite velocity or acceleration is an
// error (the orientation and covariances, unused, are not checked).
ImuSample decode_imu(std::span<const std::uint8_t> payload, MessageEncoding encoding, const MessageSource& source);
// sensor_msgs/JointState's header, names and positions (velocity and effort are not kept).
JointStateMessage decode_joint_state(std::span<const std::uint8_t> payload, MessageEncoding encoding,
                                     const MessageSource& source);

// Nanoseconds of ROS time as whole µs, rounded down (so negative times step like positive ones).
std::int64_t ros_time_us(std::int64_t ns);

}  // namespace imd
