#pragma once
// MCAP files (ROS 2's other storage): `\x89MCAP0\r\n`, records of an opcode, a 64-bit length and
// a body, the same magic at the end. The data section holds Schema, Channel and Message records,
// mostly inside Chunks (uncompressed, zstd or lz4 frames), each chunk followed by its
// MessageIndex records; the summary section after it repeats the schemas and channels and holds
// the Statistics (messages per channel) and one ChunkIndex per chunk; the Footer points to it.
// Messages come out in file order, one chunk decompressed at a time.

#include <algorithm>
#include <cstdint>
#include <map>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_topic_list.hpp"
#include "io/bag/record_cursor.hpp"
#include "io/binary_input.hpp"

namespace imd {

// Topics and counts come from the summary when it has Statistics and the channels; otherwise
// from a first pass over the data section, which skips the chunks whose MessageIndex records
// count their messages and decompresses the others. A message's file_offset is its record's byte;
// inside a compressed chunk, the chunk record's byte. CRCs are not checked.
class McapReader : public BagReader {
 public:
  // Reads the header, the footer and the summary; throws FormatError naming the file and byte.
  explicit McapReader(std::string path);

  const std::string& path() const override { return input_.path(); }
  std::string format_name() const override { return "ros2-mcap"; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  void select_topics(std::span<const std::size_t> topics) override { selection_.select(topics); }
  bool next(BagMessage& out) override;
  double fraction_done() const override {
    return data_end_ == 0 ? 1.0 : std::min(1.0, static_cast<double>(input_.offset()) / static_cast<double>(data_end_));
  }

 private:
  struct Schema {
    std::string name;
    std::string definition;
  };
  struct Channel {
    std::uint64_t record_offset = 0;  // for errors
    std::uint16_t schema = 0;
    std::string topic;
    std::string encoding;
    std::uint64_t message_count = 0;
    std::size_t topic_index = 0;
  };
  struct MessageRecord {
    std::uint16_t channel = 0;
    std::int64_t log_time_ns = 0;
    std::uint64_t offset = 0;
    std::span<const std::uint8_t> data;
  };
  // A record of the file itself (not inside a chunk).
  struct FileRecord {
    std::uint64_t offset = 0;
    std::uint8_t opcode = 0;
    std::uint64_t body_offset = 0;
    std::uint64_t length = 0;
  };

  FileRecord read_file_record(std::uint64_t end);
  RecordCursor read_body(const FileRecord& record);
  void read_summary(std::uint64_t start, std::uint64_t end);
  void add_schema(RecordCursor body);
  void add_channel(RecordCursor body, std::uint64_t record_offset);
  void count_messages();
  void build_topics();
  // The next Message record of the current chunk, the data section or the following chunks.
  bool next_message_record(MessageRecord& out);
  bool message_in(RecordCursor& records, MessageRecord& out);
  void parse_message(RecordCursor body, std::uint64_t record_offset, MessageRecord& out) const;

  BinaryInput input_;
  std::uint64_t data_start_ = 0;  // the first record after the Header
  std::uint64_t data_end_ = 0;    // the summary's start, or the footer's
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  bool has_statistics_ = false;
  std::map<std::uint16_t, std::uint64_t> statistics_counts_;  // the summary's messages per channel
  std::set<std::uint64_t> indexed_chunks_;  // chunk offsets whose MessageIndex records exist
  bool counting_ = false;                   // the first pass of count_messages()
  bool skipped_chunk_ = false;              // in that pass, the last chunk was counted by its indexes
  bool data_ended_ = false;                 // the DataEnd record was read
  std::vector<BagTopic> topics_;
  TopicSelection selection_;

  std::vector<std::uint8_t> record_buffer_;  // the current file record's body
  std::vector<std::uint8_t> chunk_buffer_;   // the current chunk decompressed
  RecordCursor chunk_;                       // the current chunk's records still to read
};

}  // namespace imd
