#pragma once
// One sqlite3 file of a ROS 2 bag (`.db3`): the `topics` table (id, name, type,
// serialization_format) and the `messages` table (id, topic_id, timestamp, data), opened
// read-only and immutable (a finished recording), streamed by prepared statements in timestamp
// order (ties by row id), one message in memory at a time.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_topic_list.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace imd {

// A message's file_offset is its row id in `messages` (a .db3 has no byte offsets to give).
// Errors name the file and, for a message, its row id.
class Ros2SqliteReader : public BagReader {
 public:
  // Opens the file and reads its topics and per-topic counts; throws FormatError naming the file.
  explicit Ros2SqliteReader(std::string path);
  ~Ros2SqliteReader() override;

  const std::string& path() const override { return path_; }
  std::string format_name() const override { return "ros2-sqlite3"; }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  void select_topics(std::span<const std::size_t> topics) override { selection_.select(topics); }
  bool next(BagMessage& out) override;
  double fraction_done() const override;
  std::string message_location(const BagMessage& m) const override {
    return path_ + ": messages row " + std::to_string(m.file_offset);
  }

 private:
  struct StatementDeleter {
    void operator()(sqlite3_stmt* s) const;
  };
  using Statement = std::unique_ptr<sqlite3_stmt, StatementDeleter>;

  void check_file_size() const;
  std::string definition_of(const std::string& type) const;  // "" when the bag has none
  Statement prepare(const char* sql) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::string path_;
  sqlite3* db_ = nullptr;
  std::vector<BagTopic> topics_;
  std::unordered_map<std::int64_t, std::size_t> topic_of_id_;
  TopicSelection selection_;
  Statement order_;  // id, topic_id, timestamp of every message, in recording order
  Statement data_;   // one message's data by its id
  std::uint64_t total_ = 0;
  std::uint64_t done_ = 0;
};

}  // namespace imd
