#pragma once
// ROS 1 bags, format 2.0: `#ROSBAG V2.0\n`, then records of a header (name=value fields, `op`
// naming the record) and data. Messages and connections sit in chunks (uncompressed, bz2 or lz4
// frames), each chunk followed by its index records; the connections and one chunk-info record
// per chunk (its message count per connection) follow the last chunk, at the bag header's
// index_pos. Messages come out in file order, one chunk decompressed at a time.

#include <algorithm>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_topic_list.hpp"
#include "io/bag/record_cursor.hpp"
#include "io/binary_input.hpp"

namespace imd {

// A message's file_offset is its record's byte in the file; inside a compressed chunk, the chunk
// record's byte. A bag without an index (index_pos 0: the recorder was stopped before closing
// it) is read through once at opening to find its connections and count their messages.
class Ros1BagReader : public BagReader {
 public:
  // Reads the bag header and the index; throws FormatError naming the file and byte.
  explicit Ros1BagReader(std::string path);

  const std::string& path() const override { return input_.path(); }
  std::string format_name() const override { return "ros1-bag"; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  void select_topics(std::span<const std::size_t> topics) override { selection_.select(topics); }
  bool next(BagMessage& out) override;
  double fraction_done() const override {
    return data_end_ == 0 ? 1.0 : std::min(1.0, static_cast<double>(input_.offset()) / static_cast<double>(data_end_));
  }

 private:
  // A record of the file itself (not inside a chunk): its header is in header_buffer_.
  struct FileRecord {
    std::uint64_t offset = 0;
    std::uint64_t data_offset = 0;
    std::uint32_t data_length = 0;
  };
  struct MessageRecord {
    std::uint32_t connection = 0;
    std::int64_t time_ns = 0;
    std::uint64_t offset = 0;
    std::span<const std::uint8_t> data;
  };

  FileRecord read_file_record(std::uint64_t end);
  RecordCursor file_record_header(const FileRecord& record) const;
  std::span<const std::uint8_t> read_file_record_data(const FileRecord& record);
  void read_index(std::uint64_t index_pos, std::uint32_t connection_count, std::uint32_t chunk_count);
  void count_without_index();
  void build_topics();
  // The next message record of the current chunk or the following ones; false at the end.
  bool next_message_record(MessageRecord& out);

  BinaryInput input_;
  std::uint64_t data_start_ = 0;  // the first record after the bag header
  std::uint64_t data_end_ = 0;    // index_pos, or the file's end without an index
  bool counting_ = false;         // the pass over an unindexed bag at opening
  std::unordered_map<std::uint32_t, BagTopic> connections_;
  std::unordered_map<std::uint32_t, std::size_t> topic_of_connection_;
  std::vector<BagTopic> topics_;
  TopicSelection selection_;

  std::vector<std::uint8_t> header_buffer_;      // the current file record's header
  std::vector<std::uint8_t> data_buffer_;        // its data (a chunk as stored)
  std::vector<std::uint8_t> chunk_buffer_;       // the current chunk decompressed
  RecordCursor chunk_;                           // the current chunk's records still to read
};

}  // namespace imd
