#include "io/bag/mcap_reader.hpp"

#include <array>
#include <limits>
#include <string_view>

#include "io/bag/chunk_decompression.hpp"
#include "io/format_error.hpp"

namespace imd {
namespace {

constexpr std::string_view kMagic("\x89MCAP0\r\n", 8);
constexpr std::uint8_t kOpHeader = 0x01;
constexpr std::uint8_t kOpFooter = 0x02;
constexpr std::uint8_t kOpSchema = 0x03;
constexpr std::uint8_t kOpChannel = 0x04;
constexpr std::uint8_t kOpMessage = 0x05;
constexpr std::uint8_t kOpChunk = 0x06;
constexpr std::uint8_t kOpMessageIndex = 0x07;
constexpr std::uint8_t kOpChunkIndex = 0x08;
constexpr std::uint8_t kOpStatistics = 0x0B;
constexpr std::uint8_t kOpDataEnd = 0x0F;
constexpr std::uint64_t kRecordPrefix = 9;    // opcode and length
constexpr std::uint64_t kFooterRecord = 29;   // prefix, summary_start, summary_offset_start, summary_crc

std::string read_string(RecordCursor& c, const char* what) {
  const auto length = c.read<std::uint32_t>(what);
  return std::string(c.take_text(length, what));
}

// A Map<K, V> or Array<T>: a 32-bit byte length, then its entries.
RecordCursor read_sized(RecordCursor& c, const char* what) {
  const auto length = c.read<std::uint32_t>(what);
  return c.sub(length, what);
}

ChunkCompression chunk_compression(const std::string& name, const RecordCursor& body) {
  if (name.empty()) return ChunkCompression::none;
  if (name == "zstd") return ChunkCompression::zstd;
  if (name == "lz4") return ChunkCompression::lz4_frame;
  throw body.error("chunk compression '" + name + "' (expected none, zstd or lz4)");
}

}  // namespace

McapReader::McapReader(std::string path) : input_(std::move(path)) {
  const std::uint64_t size = input_.size();
  std::array<char, 8> magic{};
  if (size < magic.size()) throw FormatError::at_byte(input_.path(), 0, "expected the MCAP magic; the file has " + std::to_string(size) + " bytes");
  input_.read_exact(std::as_writable_bytes(std::span(magic)), "the MCAP magic");
  if (std::string_view(magic.data(), magic.size()) != kMagic) throw FormatError::at_byte(input_.path(), 0, "expected the MCAP magic (\\x89MCAP0\\r\\n)");
  if (size < 2 * magic.size() + kRecordPrefix + kFooterRecord)
    throw FormatError::at_byte(input_.path(), size, "the file ends before an MCAP header and footer fit (truncated?)");

  // The Footer and the closing magic end every complete file.
  const std::uint64_t footer_offset = size - magic.size() - kFooterRecord;
  std::array<std::uint8_t, kFooterRecord + 8> tail{};
  input_.seek(footer_offset);
  input_.read_exact(std::as_writable_bytes(std::span(tail)), "the footer");
  RecordCursor footer(tail, BufferOrigin{&input_.path(), footer_offset, false});
  const auto opcode = footer.read<std::uint8_t>("the footer's opcode");
  const auto length = footer.read<std::uint64_t>("the footer's length");
  const auto summary_start = footer.read<std::uint64_t>("summary_start");
  footer.read<std::uint64_t>("summary_offset_start");
  footer.read<std::uint32_t>("summary_crc");
  const auto closing = footer.take_text(8, "the closing magic");
  if (opcode != kOpFooter || length != kFooterRecord - kRecordPrefix || closing != kMagic)
    throw FormatError::at_byte(input_.path(), footer_offset, "expected the MCAP footer record and the closing magic at the end of the file (truncated?)");

  input_.seek(magic.size());
  data_end_ = footer_offset;
  if (summary_start != 0) {
    if (summary_start < magic.size() + kRecordPrefix || summary_start > footer_offset)
      throw FormatError::at_byte(input_.path(), footer_offset,
                                 "the footer puts the summary at byte " + std::to_string(summary_start) + ", outside the file's records");
    data_end_ = summary_start;
  }
  const FileRecord header = read_file_record(data_end_);
  if (header.opcode != kOpHeader) throw FormatError::at_byte(input_.path(), header.offset, "expected the MCAP Header record (opcode 0x01)");
  RecordCursor header_body = read_body(header);
  read_string(header_body, "the profile");
  read_string(header_body, "the library");
  data_start_ = input_.offset();

  if (summary_start != 0) read_summary(summary_start, footer_offset);
  bool counts_known = has_statistics_;
  for (const auto& [channel, n] : statistics_counts_) {
    const auto it = channels_.find(channel);
    if (it == channels_.end()) {
      counts_known = false;
      break;
    }
    it->second.message_count = n;
  }
  if (!counts_known) count_messages();
  build_topics();
  input_.seek(data_start_);
}

McapReader::FileRecord McapReader::read_file_record(std::uint64_t end) {
  FileRecord r;
  r.offset = input_.offset();
  if (end < r.offset + kRecordPrefix)
    throw FormatError::at_byte(input_.path(), r.offset,
                               "expected a record (9 bytes at least), " + std::to_string(end - r.offset) + " bytes left before byte " + std::to_string(end));
  std::array<std::uint8_t, kRecordPrefix> prefix{};
  input_.read_exact(std::as_writable_bytes(std::span(prefix)), "a record's opcode and length");
  RecordCursor c(prefix, BufferOrigin{&input_.path(), r.offset, false});
  r.opcode = c.read<std::uint8_t>("an opcode");
  r.length = c.read<std::uint64_t>("a record length");
  r.body_offset = input_.offset();
  if (r.length > end - r.body_offset)
    throw FormatError::at_byte(input_.path(), r.offset,
                               "a record of " + std::to_string(r.length) + " bytes runs past byte " + std::to_string(end) + " (corrupt or truncated?)");
  return r;
}

RecordCursor McapReader::read_body(const FileRecord& record) {
  if (record_buffer_.size() < record.length) record_buffer_.resize(static_cast<std::size_t>(record.length));
  const std::span<std::uint8_t> body(record_buffer_.data(), static_cast<std::size_t>(record.length));
  input_.read_exact(std::as_writable_bytes(body), "a record's body");
  return RecordCursor(body, BufferOrigin{&input_.path(), record.body_offset, false});
}

void McapReader::read_summary(std::uint64_t start, std::uint64_t end) {
  input_.seek(start);
  while (input_.offset() < end) {
    const FileRecord r = read_file_record(end);
    switch (r.opcode) {
      case kOpSchema: add_schema(read_body(r)); break;
      case kOpChannel: add_channel(read_body(r), r.offset); break;
      case kOpStatistics: {
        RecordCursor body = read_body(r);
        body.read<std::uint64_t>("message_count");
        body.read<std::uint16_t>("schema_count");
        body.read<std::uint32_t>("channel_count");
        body.read<std::uint32_t>("attachment_count");
        body.read<std::uint32_t>("metadata_count");
        body.read<std::uint32_t>("chunk_count");
        body.read<std::uint64_t>("message_start_time");
        body.read<std::uint64_t>("message_end_time");
        RecordCursor counts = read_sized(body, "channel_message_counts");
        while (!counts.at_end()) {
          const auto channel = counts.read<std::uint16_t>("a channel id");
          statistics_counts_[channel] += counts.read<std::uint64_t>("a message count");
        }
        has_statistics_ = true;
        break;
      }
      case kOpChunkIndex: {
        RecordCursor body = read_body(r);
        body.read<std::uint64_t>("message_start_time");
        body.read<std::uint64_t>("message_end_time");
        const auto chunk_offset = body.read<std::uint64_t>("chunk_start_offset");
        body.read<std::uint64_t>("chunk_length");
        const RecordCursor index_offsets = read_sized(body, "message_index_offsets");
        if (!index_offsets.at_end()) indexed_chunks_.insert(chunk_offset);
        break;
      }
      default: input_.seek(r.body_offset + r.length); break;
    }
  }
}

void McapReader::add_schema(RecordCursor body) {
  const auto id = body.read<std::uint16_t>("a schema id");
  Schema s;
  s.name = read_string(body, "the schema name");
  read_string(body, "the schema encoding");
  s.definition = read_string(body, "the schema data");
  if (id == 0) throw body.error_at(0, "schema id 0 (reserved for 'no schema')");
  schemas_.emplace(id, std::move(s));
}

void McapReader::add_channel(RecordCursor body, std::uint64_t record_offset) {
  Channel c;
  c.record_offset = record_offset;
  const auto id = body.read<std::uint16_t>("a channel id");
  c.schema = body.read<std::uint16_t>("a schema id");
  c.topic = read_string(body, "the topic");
  c.encoding = read_string(body, "the message encoding");
  read_sized(body, "the channel metadata");
  channels_.emplace(id, std::move(c));
}

void McapReader::count_messages() {
  for (auto& entry : channels_) entry.second.message_count = 0;
  counting_ = true;
  input_.seek(data_start_);
  MessageRecord m;
  while (next_message_record(m)) ++channels_.at(m.channel).message_count;
  counting_ = false;
  data_ended_ = false;
  chunk_ = RecordCursor();
}

void McapReader::build_topics() {
  for (auto& [id, channel] : channels_) {
    BagTopic t;
    t.name = channel.topic;
    if (channel.schema != 0) {
      const auto schema = schemas_.find(channel.schema);
      if (schema == schemas_.end())
        throw FormatError::at_byte(input_.path(), channel.record_offset,
                                   "channel " + std::to_string(id) + " refers to schema " + std::to_string(channel.schema) + ", which the file does not define");
      t.type = ros1_style_type(schema->second.name);
      t.definition = schema->second.definition;
    }
    if (channel.encoding == "cdr") {
      t.encoding = MessageEncoding::cdr;
    } else if (channel.encoding == "ros1") {
      t.encoding = MessageEncoding::ros1;
    } else {
      throw FormatError::at_byte(input_.path(), channel.record_offset,
                                 "channel " + std::to_string(id) + " (" + channel.topic + ") has message encoding '" + channel.encoding +
                                     "'; imd reads cdr and ros1 messages");
    }
    t.message_count = channel.message_count;
    channel.topic_index = merge_topic(topics_, t);
  }
  selection_.reset(topics_.size());
}

bool McapReader::next(BagMessage& out) {
  MessageRecord m;
  while (next_message_record(m)) {
    const std::size_t topic = channels_.at(m.channel).topic_index;
    if (!selection_[topic]) continue;
    out.topic = topic;
    out.log_time_ns = m.log_time_ns;
    out.file_offset = m.offset;
    out.data = m.data;
    return true;
  }
  return false;
}

void McapReader::parse_message(RecordCursor body, std::uint64_t record_offset, MessageRecord& out) const {
  out.channel = body.read<std::uint16_t>("a channel id");
  body.read<std::uint32_t>("a sequence number");
  const auto log_time = body.read<std::uint64_t>("log_time");
  body.read<std::uint64_t>("publish_time");
  if (!channels_.contains(out.channel))
    throw body.error_at(0, "a message on channel " + std::to_string(out.channel) + ", which the file does not define");
  if (log_time > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw body.error_at(0, "a message's log_time " + std::to_string(log_time) + " ns is past year 2262");
  out.log_time_ns = static_cast<std::int64_t>(log_time);
  out.offset = record_offset;
  out.data = body.rest();
}

bool McapReader::message_in(RecordCursor& records, MessageRecord& out) {
  while (!records.at_end()) {
    const std::size_t start = records.position();
    const auto opcode = records.read<std::uint8_t>("an opcode");
    const auto length = records.read<std::uint64_t>("a record length");
    RecordCursor body = records.sub(length, "a record's body");
    if (opcode == kOpMessage) {
      parse_message(body, records.origin().file_offset_of(start), out);
      return true;
    }
    if (counting_ && opcode == kOpSchema) add_schema(body);
    if (counting_ && opcode == kOpChannel) add_channel(body, records.origin().file_offset_of(start));
  }
  return false;
}

bool McapReader::next_message_record(MessageRecord& out) {
  while (true) {
    if (message_in(chunk_, out)) return true;
    if (data_ended_ || input_.offset() >= data_end_) return false;
    const FileRecord r = read_file_record(data_end_);
    switch (r.opcode) {
      case kOpMessage: parse_message(read_body(r), r.offset, out); return true;
      case kOpChunk: {
        if (counting_ && indexed_chunks_.contains(r.offset) && !channels_.empty()) {
          // Its MessageIndex records, which follow it, count its messages.
          skipped_chunk_ = true;
          input_.seek(r.body_offset + r.length);
          break;
        }
        skipped_chunk_ = false;
        RecordCursor body = read_body(r);
        body.read<std::uint64_t>("message_start_time");
        body.read<std::uint64_t>("message_end_time");
        const auto uncompressed_size = body.read<std::uint64_t>("uncompressed_size");
        body.read<std::uint32_t>("uncompressed_crc");
        const ChunkCompression compression = chunk_compression(read_string(body, "the compression"), body);
        const auto records_length = body.read<std::uint64_t>("the records' length");
        const std::size_t records_position = body.position();
        const auto stored = body.take(records_length, "the chunk's records");
        const auto records = decompress_chunk(compression, stored, uncompressed_size, chunk_buffer_, input_.path(), r.offset);
        const bool compressed = compression != ChunkCompression::none;
        chunk_ = RecordCursor(records, BufferOrigin{&input_.path(), compressed ? r.offset : r.body_offset + records_position, compressed});
        break;
      }
      case kOpMessageIndex:
        if (counting_ && skipped_chunk_) {
          RecordCursor body = read_body(r);
          const auto channel = body.read<std::uint16_t>("a channel id");
          const auto entries = body.read<std::uint32_t>("the records' length");
          if (entries % 16 != 0) throw body.error_at(2, "a message index of " + std::to_string(entries) + " bytes (expected 16 per message)");
          const auto it = channels_.find(channel);
          if (it == channels_.end()) throw body.error_at(0, "a message index of channel " + std::to_string(channel) + ", which the summary does not define");
          it->second.message_count += entries / 16;
        } else {
          input_.seek(r.body_offset + r.length);
        }
        break;
      case kOpSchema:
      case kOpChannel:
        if (counting_) {
          if (r.opcode == kOpSchema) add_schema(read_body(r));
          else add_channel(read_body(r), r.offset);
        } else {
          input_.seek(r.body_offset + r.length);
        }
        break;
      case kOpDataEnd: data_ended_ = true; return false;
      case kOpHeader:
      case kOpFooter: throw FormatError::at_byte(input_.path(), r.offset, "a second Header or Footer record inside the data section");
      default: input_.seek(r.body_offset + r.length); break;  // attachments, metadata, indexes
    }
  }
}

}  // namespace imd
