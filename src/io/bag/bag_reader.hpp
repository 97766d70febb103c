#pragma once
// ROS bags as a container of messages: ROS 1 bags (format 2.0) and ROS 2 bags (a sqlite3 `.db3`
// with its metadata.yaml, or an MCAP file). A reader lists the topics and yields the selected
// topics' messages one at a time, in the order they were recorded, in constant memory; what a
// message means (events, IMU, joints) is the message decoders' business (io/bag/ros_messages.hpp).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace imd {

// How a topic's messages are serialised: ROS 1's packed little-endian layout, or ROS 2's CDR
// (a 4-byte encapsulation header, then aligned fields).
enum class MessageEncoding { ros1, cdr };

// One topic of a bag: its name, message type, encoding and how many messages it holds.
struct BagTopic {
  std::string name;               // e.g. "/event_camera/events"
  std::string type;               // "pkg/Type" (ROS 2's "pkg/msg/Type" is given as "pkg/Type")
  MessageEncoding encoding = MessageEncoding::ros1;  // how its messages are serialised
  std::uint64_t message_count = 0;  // from the bag's index or metadata
  std::string md5sum;      // ROS 1's md5 of the message definition ("" where the bag has none)
  std::string definition;  // the message definition text (connection, schema or message_definitions), or ""
};

// One message of a selected topic; `data` stays valid until the next call to next().
struct BagMessage {
  std::size_t topic = 0;            // index into topics()
  std::int64_t log_time_ns = 0;     // when the recorder received it (the bag's own time)
  std::uint64_t file_offset = 0;    // where its record starts in the file, for messages
  std::span<const std::uint8_t> data;  // the serialised message
};

// A bag opened for reading: its topics, then the selected topics' messages in recording order.
class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual const std::string& path() const = 0;  // the bag as opened (a ROS 2 bag's folder, or its file)
  virtual std::string format_name() const = 0;  // "ros1-bag", "ros2-sqlite3", "ros2-mcap"
  virtual const std::vector<BagTopic>& topics() const = 0;  // every topic, known once the bag is open
  // Only these topics' messages (indices into topics()) come out of next(); all by default.
  virtual void select_topics(std::span<const std::size_t> topics) = 0;
  // The next selected message in recording order; false at the end. Corrupt or truncated input
  // throws FormatError naming the file and byte offset (or the sqlite row).
  virtual bool next(BagMessage& out) = 0;
  virtual double fraction_done() const = 0;  // in [0, 1], for progress displays
  // Where the message next() gave last lies, as an error message about it begins: "FILE: byte N"
  // (its record, or the compressed chunk holding it) or "FILE: messages row N" (a .db3), FILE
  // being the bag's file that holds it (inside a folder too).
  virtual std::string message_location(const BagMessage& m) const { return path() + ": byte " + std::to_string(m.file_offset); }
};

// A ROS 1 `.bag`, a ROS 2 bag folder (metadata.yaml beside its .db3 or .mcap files), a `.db3`
// or an `.mcap` file; nullopt when `path` is none of them (by magic bytes, or the folder's
// metadata.yaml).
std::optional<std::string> detect_bag_format(const std::string& path);
// Throws FormatError naming the file when it is not a bag or cannot be read.
std::unique_ptr<BagReader> open_bag(const std::string& path);

}  // namespace imd
