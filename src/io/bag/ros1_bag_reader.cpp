#include "io/bag/ros1_bag_reader.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <string_view>

#include "io/bag/chunk_decompression.hpp"
#include "io/format_error.hpp"

namespace imd {
namespace {

constexpr std::string_view kMagic = "#ROSBAG V2.0\n";
constexpr std::uint8_t kOpMessage = 0x02;
constexpr std::uint8_t kOpBagHeader = 0x03;
constexpr std::uint8_t kOpIndex = 0x04;
constexpr std::uint8_t kOpChunk = 0x05;
constexpr std::uint8_t kOpChunkInfo = 0x06;
constexpr std::uint8_t kOpConnection = 0x07;
// Record headers hold a few short fields (a connection's definition is in its data); a larger
// header length is damage, refused before allocating it.
constexpr std::uint32_t kMaxHeaderBytes = 1u << 20;

std::string hex_op(std::uint8_t op) {
  static constexpr char digits[] = "0123456789abcdef";
  return std::string("0x") + digits[op >> 4] + digits[op & 15];
}

// A record header: length-prefixed `name=value` fields.
class Ros1Header {
 public:
  explicit Ros1Header(RecordCursor cursor) : start_(cursor.position()), origin_(cursor.origin()) {
    while (!cursor.at_end()) {
      const std::size_t field_start = cursor.position();
      const auto length = cursor.read<std::uint32_t>("a header field's length");
      const std::size_t text_start = cursor.position();
      const auto field = cursor.take(length, "a header field");
      const auto eq = std::find(field.begin(), field.end(), std::uint8_t{'='});
      if (eq == field.end()) throw cursor.error_at(field_start, "a header field without '=' (expected name=value)");
      const std::size_t name_length = static_cast<std::size_t>(eq - field.begin());
      fields_.push_back({std::string_view(reinterpret_cast<const char*>(field.data()), name_length), field.subspan(name_length + 1),
                         text_start + name_length + 1});
    }
  }

  bool has(std::string_view name) const { return find(name) != nullptr; }
  std::uint8_t op() const { return integer<std::uint8_t>("op"); }
  template <typename T>
  T integer(std::string_view name) const {
    const Field& f = require(name);
    if (f.value.size() != sizeof(T))
      throw origin_.error_at(f.position, "field '" + std::string(name) + "' has " + std::to_string(f.value.size()) + " bytes, expected " +
                                             std::to_string(sizeof(T)));
    T v;
    std::memcpy(&v, f.value.data(), sizeof(T));
    return v;
  }
  // A ROS time: seconds then nanoseconds, 32 bits each.
  std::int64_t time_ns(std::string_view name) const {
    const auto both = integer<std::uint64_t>(name);
    return static_cast<std::int64_t>(both & 0xffffffffu) * 1'000'000'000 + static_cast<std::int64_t>(both >> 32);
  }
  std::string text(std::string_view name) const {
    const Field& f = require(name);
    return {reinterpret_cast<const char*>(f.value.data()), f.value.size()};
  }
  std::string text_or_empty(std::string_view name) const { return has(name) ? text(name) : std::string(); }

 private:
  struct Field {
    std::string_view name;
    std::span<const std::uint8_t> value;
    std::size_t position;
  };
  const Field* find(std::string_view name) const {
    for (const Field& f : fields_)
      if (f.name == name) return &f;
    return nullptr;
  }
  const Field& require(std::string_view name) const {
    const Field* f = find(name);
    if (!f) throw origin_.error_at(start_, "record header without the field '" + std::string(name) + "'");
    return *f;
  }

  std::size_t start_;
  BufferOrigin origin_;
  std::vector<Field> fields_;
};

// A connection record: `conn` and `topic` in its header, the publisher's connection header
// (type, md5sum, message_definition) as its data.
void add_connection(std::unordered_map<std::uint32_t, BagTopic>& connections, const Ros1Header& header, RecordCursor data) {
  const auto id = header.integer<std::uint32_t>("conn");
  const Ros1Header details(data);
  BagTopic topic;
  topic.name = header.text("topic");
  topic.type = details.text("type");
  topic.md5sum = details.text("md5sum");
  topic.definition = details.text_or_empty("message_definition");
  topic.encoding = MessageEncoding::ros1;
  connections.emplace(id, std::move(topic));
}

ChunkCompression chunk_compression(const std::string& name, const RecordCursor& header) {
  if (name == "none") return ChunkCompression::none;
  if (name == "bz2") return ChunkCompression::bz2;
  if (name == "lz4") return ChunkCompression::lz4_frame;
  throw header.error_at(0, "chunk compression '" + name + "' (expected none, bz2 or lz4)");
}

}  // namespace

Ros1BagReader::Ros1BagReader(std::string path) : input_(std::move(path)) {
  std::array<char, kMagic.size()> magic{};
  if (input_.size() < magic.size())
    throw FormatError::at_byte(input_.path(), 0, "expected '#ROSBAG V2.0' (a ROS 1 bag); the file has " + std::to_string(input_.size()) + " bytes");
  input_.read_exact(std::as_writable_bytes(std::span(magic)), "the bag's magic line");
  const std::string_view seen(magic.data(), magic.size());
  if (seen != kMagic) {
    if (seen.starts_with("#ROSBAG V"))
      throw FormatError::at_byte(input_.path(), 0, "ROS bag version " + std::string(seen.substr(9, 3)) + "; imd reads version 2.0");
    throw FormatError::at_byte(input_.path(), 0, "expected '#ROSBAG V2.0' (a ROS 1 bag)");
  }
  const FileRecord bag = read_file_record(input_.size());
  const Ros1Header header(file_record_header(bag));
  if (header.op() != kOpBagHeader)
    throw FormatError::at_byte(input_.path(), bag.offset, "expected the bag header record (op 0x03), found op " + hex_op(header.op()));
  if (header.has("encryptor"))
    throw FormatError::at_byte(input_.path(), bag.offset, "an encrypted bag (" + header.text("encryptor") + "); imd reads unencrypted bags");
  const auto index_pos = header.integer<std::uint64_t>("index_pos");
  const auto connection_count = header.integer<std::uint32_t>("conn_count");
  const auto chunk_count = header.integer<std::uint32_t>("chunk_count");
  data_start_ = bag.data_offset + bag.data_length;
  if (index_pos == 0) {
    data_end_ = input_.size();
    count_without_index();
  } else {
    if (index_pos < data_start_ || index_pos > input_.size())
      throw FormatError::at_byte(input_.path(), bag.offset,
                                 "the bag header puts the index at byte " + std::to_string(index_pos) + ", outside the file's " +
                                     std::to_string(data_start_) + ".." + std::to_string(input_.size()) +
                                     " (truncated? `rosbag reindex` rebuilds the index)");
    data_end_ = index_pos;
    read_index(index_pos, connection_count, chunk_count);
  }
  build_topics();
  input_.seek(data_start_);
}

Ros1BagReader::FileRecord Ros1BagReader::read_file_record(std::uint64_t end) {
  FileRecord r;
  r.offset = input_.offset();
  if (end < r.offset + 8)
    throw FormatError::at_byte(input_.path(), r.offset,
                               "expected a record (8 bytes at least), " + std::to_string(end - r.offset) + " bytes left before byte " + std::to_string(end) +
                                   " (truncated?)");
  std::uint32_t header_length = 0;
  input_.read_exact(std::as_writable_bytes(std::span(&header_length, 1)), "a record's header length");
  if (header_length > kMaxHeaderBytes || header_length > end - r.offset - 8)
    throw FormatError::at_byte(input_.path(), r.offset,
                               "a record header of " + std::to_string(header_length) + " bytes runs past byte " + std::to_string(end) + " (corrupt or truncated?)");
  header_buffer_.resize(header_length);
  input_.read_exact(std::as_writable_bytes(std::span(header_buffer_)), "a record header");
  input_.read_exact(std::as_writable_bytes(std::span(&r.data_length, 1)), "a record's data length");
  r.data_offset = input_.offset();
  if (r.data_length > end - r.data_offset)
    throw FormatError::at_byte(input_.path(), r.data_offset - 4,
                               "a record's data of " + std::to_string(r.data_length) + " bytes runs past byte " + std::to_string(end) + " (corrupt or truncated?)");
  return r;
}

RecordCursor Ros1BagReader::file_record_header(const FileRecord& record) const {
  return RecordCursor(header_buffer_, BufferOrigin{&input_.path(), record.offset + 4, false});
}

std::span<const std::uint8_t> Ros1BagReader::read_file_record_data(const FileRecord& record) {
  if (data_buffer_.size() < record.data_length) data_buffer_.resize(record.data_length);
  input_.read_exact(std::as_writable_bytes(std::span(data_buffer_.data(), record.data_length)), "a record's data");
  return {data_buffer_.data(), record.data_length};
}

void Ros1BagReader::read_index(std::uint64_t index_pos, std::uint32_t connection_count, std::uint32_t chunk_count) {
  input_.seek(index_pos);
  std::uint64_t connections_read = 0, chunks_read = 0;
  std::map<std::uint32_t, std::uint64_t> counts;
  std::map<std::uint32_t, std::uint64_t> counted_at;  // where a count of each connection was read
  while (input_.offset() < input_.size()) {
    const FileRecord r = read_file_record(input_.size());
    const Ros1Header header(file_record_header(r));
    const auto data = read_file_record_data(r);
    const RecordCursor data_cursor(data, BufferOrigin{&input_.path(), r.data_offset, false});
    if (header.op() == kOpConnection) {
      add_connection(connections_, header, data_cursor);
      ++connections_read;
    } else if (header.op() == kOpChunkInfo) {
      if (header.integer<std::uint32_t>("ver") != 1)
        throw FormatError::at_byte(input_.path(), r.offset, "chunk info version " + std::to_string(header.integer<std::uint32_t>("ver")) + " (expected 1)");
      const auto entries = header.integer<std::uint32_t>("count");
      if (std::uint64_t{entries} * 8 != r.data_length)
        throw FormatError::at_byte(input_.path(), r.offset,
                                   "chunk info of " + std::to_string(entries) + " connections has " + std::to_string(r.data_length) + " bytes of data (expected " +
                                       std::to_string(std::uint64_t{entries} * 8) + ")");
      RecordCursor c = data_cursor;
      for (std::uint32_t i = 0; i < entries; ++i) {
        const auto connection = c.read<std::uint32_t>("a connection id");
        counts[connection] += c.read<std::uint32_t>("a message count");
        counted_at.emplace(connection, r.offset);
      }
      ++chunks_read;
    } else {
      throw FormatError::at_byte(input_.path(), r.offset,
                                 "expected a connection (op 0x07) or chunk info (op 0x06) record in the index, found op " + hex_op(header.op()));
    }
  }
  if (connections_read != connection_count || chunks_read != chunk_count)
    throw FormatError::at_byte(input_.path(), index_pos,
                               "the index holds " + std::to_string(connections_read) + " connections and " + std::to_string(chunks_read) +
                                   " chunk infos, the bag header says " + std::to_string(connection_count) + " and " + std::to_string(chunk_count) +
                                   " (truncated?)");
  for (const auto& [connection, n] : counts) {
    const auto it = connections_.find(connection);
    if (it == connections_.end())
      throw FormatError::at_byte(input_.path(), counted_at[connection],
                                 "chunk info counts messages of connection " + std::to_string(connection) + ", which the index does not define");
    it->second.message_count = n;
  }
}

void Ros1BagReader::count_without_index() {
  counting_ = true;
  input_.seek(data_start_);
  MessageRecord m;
  while (next_message_record(m)) ++connections_.at(m.connection).message_count;
  counting_ = false;
  chunk_ = RecordCursor();
}

void Ros1BagReader::build_topics() {
  std::vector<std::uint32_t> ids;
  for (const auto& entry : connections_) ids.push_back(entry.first);
  std::sort(ids.begin(), ids.end());
  for (const std::uint32_t id : ids) topic_of_connection_[id] = merge_topic(topics_, connections_.at(id));
  selection_.reset(topics_.size());
}

bool Ros1BagReader::next(BagMessage& out) {
  MessageRecord m;
  while (next_message_record(m)) {
    const std::size_t topic = topic_of_connection_.at(m.connection);
    if (!selection_[topic]) continue;
    out.topic = topic;
    out.log_time_ns = m.time_ns;
    out.file_offset = m.offset;
    out.data = m.data;
    return true;
  }
  return false;
}

bool Ros1BagReader::next_message_record(MessageRecord& out) {
  while (true) {
    while (!chunk_.at_end()) {
      const std::size_t start = chunk_.position();
      const auto header_length = chunk_.read<std::uint32_t>("a record's header length");
      const Ros1Header header(chunk_.sub(header_length, "a record header"));
      const auto data_length = chunk_.read<std::uint32_t>("a record's data length");
      const RecordCursor data = chunk_.sub(data_length, "a record's data");
      if (header.op() == kOpMessage) {
        out.connection = header.integer<std::uint32_t>("conn");
        if (!connections_.contains(out.connection))
          throw chunk_.error_at(start, "a message of connection " + std::to_string(out.connection) +
                                           (counting_ ? ", which no earlier connection record defines" : ", which the bag's index does not define"));
        out.time_ns = header.time_ns("time");
        out.offset = chunk_.origin().file_offset_of(start);
        out.data = data.buffer().subspan(data.position(), data.remaining());
        return true;
      }
      if (header.op() != kOpConnection)
        throw chunk_.error_at(start, "op " + hex_op(header.op()) + " inside a chunk (expected messages and connections)");
      if (counting_) {
        add_connection(connections_, header, data);
      } else if (!connections_.contains(header.integer<std::uint32_t>("conn"))) {
        throw chunk_.error_at(start, "connection " + std::to_string(header.integer<std::uint32_t>("conn")) + " is not in the bag's index");
      }
    }
    if (input_.offset() >= data_end_) return false;
    const FileRecord r = read_file_record(data_end_);
    const RecordCursor header_cursor = file_record_header(r);
    const Ros1Header header(header_cursor);
    switch (header.op()) {
      case kOpChunk: {
        const ChunkCompression compression = chunk_compression(header.text("compression"), header_cursor);
        const auto size = header.integer<std::uint32_t>("size");
        const auto stored = read_file_record_data(r);
        const auto records = decompress_chunk(compression, stored, size, chunk_buffer_, input_.path(), r.offset);
        const bool compressed = compression != ChunkCompression::none;
        chunk_ = RecordCursor(records, BufferOrigin{&input_.path(), compressed ? r.offset : r.data_offset, compressed});
        break;
      }
      case kOpIndex:
      case kOpConnection:
      case kOpChunkInfo:
        // Index records (the file's own index is found through index_pos, not here).
        input_.seek(r.data_offset + r.data_length);
        break;
      default:
        throw FormatError::at_byte(input_.path(), r.offset,
                                   "expected a chunk (op 0x05) or an index record (op 0x04), found op " + hex_op(header.op()));
    }
  }
}

}  // namespace imd
