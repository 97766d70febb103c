#include "io/bag/ros2_sqlite_reader.hpp"

#include <sqlite3.h>

#include <array>
#include <filesystem>
#include <fstream>

#include "io/format_error.hpp"

namespace imd {
namespace {

// The path as a file: URI (RFC 3986: everything but unreserved characters and '/' escaped).
std::string file_uri(const std::string& path) {
  static constexpr char hex[] = "0123456789ABCDEF";
  std::string uri = "file:";
  for (const char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      uri += ch;
    } else {
      uri += '%';
      uri += hex[c >> 4];
      uri += hex[c & 15];
    }
  }
  // A finished recording: no locks, no journal, nothing written.
  return uri + "?immutable=1";
}

std::uint32_t big_endian(const std::array<unsigned char, 100>& h, std::size_t at, std::size_t bytes) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < bytes; ++i) v = (v << 8) | h[at + i];
  return v;
}

std::string column_text(sqlite3_stmt* s, int column) {
  const auto* text = sqlite3_column_text(s, column);
  return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(s, column))) : std::string();
}

}  // namespace

void Ros2SqliteReader::StatementDeleter::operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }

Ros2SqliteReader::Ros2SqliteReader(std::string path) : path_(std::move(path)) {
  check_file_size();
  const int rc = sqlite3_open_v2(file_uri(path_).c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  if (rc != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw FormatError::in_file(path_, "cannot open as sqlite3: " + why);
  }
  try {
    const Statement topics = prepare("SELECT id, name, type, serialization_format FROM topics ORDER BY id");
    int step;
    while ((step = sqlite3_step(topics.get())) == SQLITE_ROW) {
      const std::int64_t id = sqlite3_column_int64(topics.get(), 0);
      if (sqlite3_column_type(topics.get(), 0) != SQLITE_INTEGER || sqlite3_column_type(topics.get(), 1) != SQLITE_TEXT ||
          sqlite3_column_type(topics.get(), 2) != SQLITE_TEXT || sqlite3_column_type(topics.get(), 3) != SQLITE_TEXT)
        fail("topics row " + std::to_string(id) + ": expected an integer id and text name, type and serialization_format");
      BagTopic t;
      t.name = column_text(topics.get(), 1);
      t.type = ros1_style_type(column_text(topics.get(), 2));
      const std::string serialization = column_text(topics.get(), 3);
      if (serialization != "cdr")
        fail("topic " + t.name + " has serialization format '" + serialization + "'; imd reads cdr");
      t.encoding = MessageEncoding::cdr;
      t.definition = definition_of(column_text(topics.get(), 2));
      topic_of_id_[id] = merge_topic(topics_, t);
    }
    if (step != SQLITE_DONE) fail(std::string("reading the topics table: ") + sqlite3_errmsg(db_));

    const Statement counts = prepare("SELECT topic_id, COUNT(*) FROM messages GROUP BY topic_id");
    while ((step = sqlite3_step(counts.get())) == SQLITE_ROW) {
      const std::int64_t topic_id = sqlite3_column_int64(counts.get(), 0);
      const auto n = static_cast<std::uint64_t>(sqlite3_column_int64(counts.get(), 1));
      const auto it = topic_of_id_.find(topic_id);
      if (sqlite3_column_type(counts.get(), 0) != SQLITE_INTEGER || it == topic_of_id_.end())
        fail(std::to_string(n) + " messages of topic_id " + column_text(counts.get(), 0) + ", which the topics table does not define");
      topics_[it->second].message_count += n;
      total_ += n;
    }
    if (step != SQLITE_DONE) fail(std::string("counting the messages: ") + sqlite3_errmsg(db_));
    // Recording order without sorting the data: the timestamp index gives (timestamp, id) in
    // order, and each selected message's data is then read by its id.
    order_ = prepare("SELECT id, topic_id, timestamp FROM messages ORDER BY timestamp, id");
    data_ = prepare("SELECT data FROM messages WHERE id = ?");
  } catch (...) {
    order_.reset();
    data_.reset();
    sqlite3_close_v2(db_);
    throw;
  }
  selection_.reset(topics_.size());
}

Ros2SqliteReader::~Ros2SqliteReader() {
  order_.reset();
  data_.reset();
  sqlite3_close_v2(db_);
}

std::string Ros2SqliteReader::definition_of(const std::string& type) const {
  // Bags of rosbag2's schema 4 and later keep each type's definition; older ones have no table.
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT encoded_message_definition FROM message_definitions WHERE topic_type = ?", -1, &raw, nullptr) != SQLITE_OK) {
    sqlite3_finalize(raw);
    return "";
  }
  const Statement s(raw);
  sqlite3_bind_text(s.get(), 1, type.c_str(), static_cast<int>(type.size()), SQLITE_TRANSIENT);
  return sqlite3_step(s.get()) == SQLITE_ROW ? column_text(s.get(), 0) : std::string();
}

void Ros2SqliteReader::check_file_size() const {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec)) throw FormatError::in_file(path_, "cannot open: not a regular file");
  const std::uint64_t size = std::filesystem::file_size(path_, ec);
  std::array<unsigned char, 100> header{};
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw FormatError::in_file(path_, "cannot open");
  in.read(reinterpret_cast<char*>(header.data()), header.size());
  static constexpr char kMagic[] = "SQLite format 3";  // and its NUL
  if (ec || size < header.size() || !std::equal(kMagic, kMagic + sizeof kMagic, header.begin()))
    throw FormatError::at_byte(path_, 0, "expected 'SQLite format 3' (a ROS 2 .db3 file)");
  std::uint64_t page_size = big_endian(header, 16, 2);
  if (page_size == 1) page_size = 65536;
  const std::uint64_t pages = big_endian(header, 28, 4);
  // The header's page count is valid when its change counter matches version-valid-for.
  if (pages != 0 && big_endian(header, 24, 4) == big_endian(header, 92, 4) && size < page_size * pages)
    throw FormatError::at_byte(path_, size, "the file ends here, its header says " + std::to_string(pages) + " pages of " +
                                                std::to_string(page_size) + " bytes (truncated?)");
  if (std::filesystem::file_size(path_ + "-wal", ec) > 0 && !ec)
    throw FormatError::in_file(path_, "has an unmerged write-ahead log beside it (" + path_ + "-wal): is it still being recorded?");
}

Ros2SqliteReader::Statement Ros2SqliteReader::prepare(const char* sql) const {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, sql, -1, &s, nullptr) != SQLITE_OK) {
    sqlite3_finalize(s);
    fail(std::string("not a ROS 2 bag (") + sqlite3_errmsg(db_) + ")");
  }
  return Statement(s);
}

void Ros2SqliteReader::fail(const std::string& what) const { throw FormatError::in_file(path_, what); }

bool Ros2SqliteReader::next(BagMessage& out) {
  while (true) {
    const int step = sqlite3_step(order_.get());
    if (step == SQLITE_DONE) return false;
    if (step != SQLITE_ROW) fail(std::string("reading the messages: ") + sqlite3_errmsg(db_));
    ++done_;
    const std::int64_t id = sqlite3_column_int64(order_.get(), 0);
    if (sqlite3_column_type(order_.get(), 1) != SQLITE_INTEGER || sqlite3_column_type(order_.get(), 2) != SQLITE_INTEGER)
      fail("messages row " + std::to_string(id) + ": topic_id and timestamp are not integers");
    const auto topic = topic_of_id_.find(sqlite3_column_int64(order_.get(), 1));
    if (topic == topic_of_id_.end()) fail("messages row " + std::to_string(id) + ": its topic_id is not in the topics table");
    if (!selection_[topic->second]) continue;
    sqlite3_reset(data_.get());
    sqlite3_bind_int64(data_.get(), 1, id);
    if (sqlite3_step(data_.get()) != SQLITE_ROW) fail("messages row " + std::to_string(id) + ": cannot read its data: " + sqlite3_errmsg(db_));
    const int type = sqlite3_column_type(data_.get(), 0);
    if (type != SQLITE_BLOB) fail("messages row " + std::to_string(id) + ": its data is not a blob");
    const auto* bytes = static_cast<const std::uint8_t*>(sqlite3_column_blob(data_.get(), 0));
    const auto n = static_cast<std::size_t>(sqlite3_column_bytes(data_.get(), 0));
    out.topic = topic->second;
    out.log_time_ns = sqlite3_column_int64(order_.get(), 2);
    out.file_offset = static_cast<std::uint64_t>(id);
    out.data = bytes ? std::span<const std::uint8_t>(bytes, n) : std::span<const std::uint8_t>();
    return true;
  }
}

double Ros2SqliteReader::fraction_done() const { return total_ == 0 ? 1.0 : static_cast<double>(done_) / static_cast<double>(total_); }

}  // namespace imd
