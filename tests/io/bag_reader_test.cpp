// The bag containers against bags imd did not write: the real event-camera recordings (ROS 1,
// ROS 2 sqlite3 and MCAP, converted by their own tools), ROS 1 bags written by Debian's
// python3-rosbag, and ROS 2 bags written by tests/io/write_ros2_bags.py (an MCAP writer from the
// specification, Python's sqlite3); then truncated and corrupted copies of them.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

// A named namespace: the unity build compiles several test files as one.
namespace imd::bag_container_test {

namespace fs = std::filesystem;

// A message as a manifest line gives it, or as imd read it.
struct Message {
  std::string topic, type;
  MessageEncoding encoding = MessageEncoding::ros1;
  std::int64_t time_ns = 0;
  std::vector<std::uint8_t> data;
  bool operator==(const Message&) const = default;
};

std::vector<std::uint8_t> from_hex(const std::string& hex) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) out.push_back(static_cast<std::uint8_t>(std::stoi(hex.substr(i, 2), nullptr, 16)));
  return out;
}

// The manifest the writing script left beside a bag. ROS 1 manifests have no encoding column.
std::vector<Message> read_manifest(const std::string& path, bool ros1) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::vector<Message> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    Message m;
    std::string encoding = "ros1", hex;
    fields >> m.topic >> m.type;
    if (!ros1) fields >> encoding;
    fields >> m.time_ns >> hex;
    m.encoding = encoding == "cdr" ? MessageEncoding::cdr : MessageEncoding::ros1;
    m.data = from_hex(hex);
    out.push_back(std::move(m));
  }
  return out;
}

std::vector<Message> read_messages(BagReader& bag) {
  std::vector<Message> out;
  BagMessage m;
  while (bag.next(m)) {
    const BagTopic& t = bag.topics().at(m.topic);
    out.push_back({t.name, t.type, t.encoding, m.log_time_ns, {m.data.begin(), m.data.end()}});
  }
  return out;
}

// The topics a manifest's messages imply: name, type, encoding and count.
void expect_topics_of(const BagReader& bag, const std::vector<Message>& expected) {
  std::map<std::string, std::uint64_t> counts;
  for (const Message& m : expected) ++counts[m.topic];
  ASSERT_EQ(bag.topics().size(), counts.size()) << bag.path();
  for (const BagTopic& t : bag.topics()) {
    EXPECT_EQ(t.message_count, counts[t.name]) << bag.path() << " " << t.name;
    const auto first = std::find_if(expected.begin(), expected.end(), [&](const Message& m) { return m.topic == t.name; });
    ASSERT_NE(first, expected.end()) << t.name;
    EXPECT_EQ(t.type, first->type) << bag.path();
    EXPECT_EQ(t.encoding, first->encoding) << bag.path();
  }
}

// Opens and reads a whole bag: "" when it reads through, else the FormatError's message. Any
// other exception fails the test.
std::string read_error(const std::string& path) {
  try {
    auto bag = open_bag(path);
    BagMessage m;
    while (bag->next(m)) {
    }
    return "";
  } catch (const FormatError& e) {
    return e.what();
  }
}

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

// Each top-level record's offset in a ROS 1 bag (after the magic line): a walker of its own.
std::vector<std::size_t> ros1_record_offsets(const std::string& bytes) {
  std::vector<std::size_t> out;
  for (std::size_t at = 13; at + 8 <= bytes.size();) {
    out.push_back(at);
    const std::size_t header = le32(bytes, at);
    at += 8 + header + le32(bytes, at + 4 + header);
  }
  return out;
}

// Each record's offset in an MCAP file, from the first after the magic to the footer.
std::vector<std::size_t> mcap_record_offsets(const std::string& bytes) {
  std::vector<std::size_t> out;
  for (std::size_t at = 8; at + 9 <= bytes.size() - 8;) {
    out.push_back(at);
    std::uint64_t length;
    std::memcpy(&length, bytes.data() + at + 1, 8);
    at += 9 + length;
  }
  return out;
}

// Every prefix at a record boundary and at every `stride`-th byte must be refused with a
// FormatError naming the file and a byte.
void expect_truncations_refused(const std::string& bytes, const std::vector<std::size_t>& boundaries, std::size_t stride,
                                const std::string& path) {
  std::vector<std::size_t> cuts = boundaries;
  for (std::size_t n = 0; n < bytes.size(); n += stride) cuts.push_back(n);
  for (const std::size_t n : cuts) {
    if (n >= bytes.size()) continue;
    test::write_bytes(path, bytes.substr(0, n));
    const std::string error = read_error(path);
    EXPECT_EQ(error.rfind(path + ": byte ", 0), 0u) << "cut at " << n << ": " << (error.empty() ? "no error" : error);
  }
}

// Every `stride`-th byte inverted in turn: a FormatError naming the file, or a bag read through.
void expect_corruption_handled(const std::string& bytes, std::size_t stride, const std::string& path) {
  std::size_t refused = 0;
  for (std::size_t i = 0; i < bytes.size(); i += stride) {
    std::string damaged = bytes;
    damaged[i] = static_cast<char>(~damaged[i]);
    test::write_bytes(path, damaged);
    const std::string error = read_error(path);
    if (!error.empty()) {
      ++refused;
      EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << "byte " << i << ": " << error;
    }
  }
  EXPECT_GT(refused, 0u);
}

// Bags written by a Python script of tests/io, once per test suite.
class ScriptBags : public ::testing::Test {
 protected:
  static std::string generate(const char* script) {
    dir_ = std::make_unique<test::TempDir>();
    const std::string path = (fs::path(__FILE__).parent_path() / script).string();
    const auto result = test::run_command("/usr/bin/python3 " + path + " " + dir_->path().string());
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return dir_->path().string();
  }
  static void TearDownTestSuite() { dir_.reset(); }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static inline std::unique_ptr<test::TempDir> dir_;
};

class Ros1Bags : public ScriptBags {
 protected:
  static void SetUpTestSuite() { generate("write_ros1_bags.py"); }
};

class Ros2Bags : public ScriptBags {
 protected:
  static void SetUpTestSuite() { generate("write_ros2_bags.py"); }
};

TEST_F(Ros1Bags, ReadWhatRosbagWroteInEachCompression) {
  for (const std::string name : {"none", "bz2", "lz4"}) {
    const auto expected = read_manifest(file(name + ".manifest"), true);
    ASSERT_EQ(expected.size(), 31u);
    auto bag = open_bag(file(name + ".bag"));
    EXPECT_EQ(bag->format_name(), "ros1-bag");
    expect_topics_of(*bag, expected);
    for (const BagTopic& t : bag->topics()) {
      // std_msgs/String's md5 and definition, as every ROS 1 installation has them.
      if (t.type == "std_msgs/String") {
        EXPECT_EQ(t.md5sum, "992ce8a1687cec8c8bd883ec73ca41d1");
        EXPECT_EQ(t.definition, "string data\n");
      }
    }
    EXPECT_EQ(read_messages(*bag), expected) << name;
    EXPECT_DOUBLE_EQ(bag->fraction_done(), 1.0);
  }
}

TEST_F(Ros1Bags, SelectedTopicsOnly) {
  auto bag = open_bag(file("lz4.bag"));
  std::vector<Message> expected;
  for (const Message& m : read_manifest(file("lz4.manifest"), true))
    if (m.topic == "/imu") expected.push_back(m);
  for (std::size_t t = 0; t < bag->topics().size(); ++t) {
    if (bag->topics()[t].name == "/imu") {
      const std::size_t selected[] = {t};
      bag->select_topics(selected);
    }
  }
  EXPECT_EQ(read_messages(*bag), expected);
  const std::size_t missing[] = {bag->topics().size()};
  EXPECT_THROW(bag->select_topics(missing), std::out_of_range);
}

TEST_F(Ros1Bags, BagWithoutIndexIsCountedByReadingIt) {
  // What a recorder stopped before closing leaves: index_pos 0 and no index after the chunks.
  for (const std::string name : {"none", "lz4"}) {
    std::string bytes = test::read_bytes(file(name + ".bag"));
    const std::size_t index_pos_field = bytes.find("index_pos=") + 10;
    std::uint64_t index_pos;
    std::memcpy(&index_pos, bytes.data() + index_pos_field, 8);
    bytes.resize(index_pos);
    std::memset(bytes.data() + index_pos_field, 0, 8);
    const std::string path = file(name + "-unindexed.bag");
    test::write_bytes(path, bytes);
    const auto expected = read_manifest(file(name + ".manifest"), true);
    auto bag = open_bag(path);
    expect_topics_of(*bag, expected);
    EXPECT_EQ(read_messages(*bag), expected);
  }
}

TEST_F(Ros1Bags, TruncationIsRefusedWithTheByte) {
  for (const std::string name : {"none", "lz4"}) {
    const std::string bytes = test::read_bytes(file(name + ".bag"));
    expect_truncations_refused(bytes, ros1_record_offsets(bytes), 11, file("cut.bag"));
  }
}

TEST_F(Ros1Bags, CorruptBytesAreRefusedOrRead) {
  for (const std::string name : {"none", "bz2", "lz4"}) expect_corruption_handled(test::read_bytes(file(name + ".bag")), 17, file("damaged.bag"));
}

TEST_F(Ros1Bags, HugeLengthsAreRefusedWithTheirByte) {
  const std::string bytes = test::read_bytes(file("lz4.bag"));
  const auto records = ros1_record_offsets(bytes);
  ASSERT_GE(records.size(), 3u);
  const std::size_t chunk = records[1];  // the first chunk, after the bag header
  const std::string path = file("huge.bag");
  std::string damaged = bytes;
  const std::uint32_t huge = 0xfffffff0u;
  std::memcpy(damaged.data() + chunk, &huge, 4);
  test::write_bytes(path, damaged);
  EXPECT_EQ(read_error(path).rfind(path + ": byte " + std::to_string(chunk) + ": a record header of 4294967280 bytes", 0), 0u) << read_error(path);
  damaged = bytes;
  const std::size_t data_length = chunk + 4 + le32(bytes, chunk);
  std::memcpy(damaged.data() + data_length, &huge, 4);
  test::write_bytes(path, damaged);
  EXPECT_EQ(read_error(path).rfind(path + ": byte " + std::to_string(data_length) + ": a record's data of 4294967280 bytes", 0), 0u)
      << read_error(path);
  // The chunk's declared uncompressed size doubled: the LZ4 frame holds less.
  damaged = bytes;
  const std::size_t size_field = bytes.find("size=", chunk) + 5;
  std::memcpy(damaged.data() + size_field, &huge, 4);
  test::write_bytes(path, damaged);
  EXPECT_EQ(read_error(path), path + ": byte " + std::to_string(chunk) + ": the chunk's data decompresses to " +
                                  std::to_string(le32(bytes, size_field)) + " bytes, it declares 4294967280");
}

TEST_F(Ros1Bags, EncryptedBagIsRefused) {
  // The bag header record with rosbag's encryptor field added, its padding shortened to match.
  const std::string bytes = test::read_bytes(file("none.bag"));
  const std::size_t header_length = le32(bytes, 13);
  const std::string field = "encryptor=rosbag/AesCbcEncryptor";
  std::string header = bytes.substr(17, header_length);
  header += std::string(1, static_cast<char>(field.size())) + std::string(3, '\0') + field;
  const std::size_t padding = le32(bytes, 17 + header_length) - field.size() - 4;
  auto u32 = [](std::size_t v) {
    std::string out(4, '\0');
    const auto v32 = static_cast<std::uint32_t>(v);
    std::memcpy(out.data(), &v32, 4);
    return out;
  };
  const std::string damaged = bytes.substr(0, 13) + u32(header.size()) + header + u32(padding) + std::string(padding, ' ') +
                              bytes.substr(13 + 8 + header_length + le32(bytes, 17 + header_length));
  ASSERT_EQ(damaged.size(), bytes.size());
  const std::string path = file("encrypted.bag");
  test::write_bytes(path, damaged);
  EXPECT_EQ(read_error(path), path + ": byte 13: an encrypted bag (rosbag/AesCbcEncryptor); imd reads unencrypted bags");
}

TEST_F(Ros2Bags, OtherEncodingsAreRefusedNamingTheTopic) {
  std::string bytes = test::read_bytes(file("zstd.mcap"));
  const std::string cdr("\x03\0\0\0cdr", 7);
  for (std::size_t at = bytes.find(cdr); at != std::string::npos; at = bytes.find(cdr, at)) bytes.replace(at, 7, std::string("\x03\0\0\0xyz", 7));
  const std::string path = file("json.mcap");
  test::write_bytes(path, bytes);
  test::expect_format_error([&] { open_bag(path); }, "channel 1 (/chatter) has message encoding 'xyz'; imd reads cdr and ros1 messages");
  fs::copy_file(file("split/split_0.db3"), file("json.db3"));
  const auto result = test::run_command("/usr/bin/python3 -c \"import sqlite3, sys; db = sqlite3.connect(sys.argv[1]); "
                                        "db.execute(\\\"UPDATE topics SET serialization_format = 'json' WHERE id = 3\\\"); db.commit()\" " +
                                        file("json.db3"));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  test::expect_format_error([&] { open_bag(file("json.db3")); }, file("json.db3") + ": topic /odd has serialization format 'json'; imd reads cdr");
}

TEST_F(Ros2Bags, McapInEveryLayoutAndCompression) {
  for (const std::string name : {"unchunked", "plain", "zstd", "lz4", "lz4_nostats", "zstd_nosummary"}) {
    const auto expected = read_manifest(file(name + ".manifest"), false);
    ASSERT_EQ(expected.size(), 40u);
    auto bag = open_bag(file(name + ".mcap"));
    EXPECT_EQ(bag->format_name(), "ros2-mcap");
    expect_topics_of(*bag, expected);
    EXPECT_EQ(read_messages(*bag), expected) << name;
    EXPECT_EQ(bag->topics().at(0).definition, "string data\n") << name;
  }
}

TEST_F(Ros2Bags, McapCountsFromMessageIndexesWithoutDecompressing) {
  // A damaged chunk payload in a file without Statistics: opening counts from the message
  // indexes, so it succeeds; reading reaches the chunk and refuses it at its byte.
  std::string bytes = test::read_bytes(file("lz4_nostats.mcap"));
  std::size_t chunk = 0;
  for (const std::size_t at : mcap_record_offsets(bytes))
    if (bytes[at] == 0x06 && chunk == 0) chunk = at;
  ASSERT_NE(chunk, 0u);
  const std::size_t frame = bytes.find("\x04\x22\x4d\x18", chunk);
  for (std::size_t i = frame + 12; i < frame + 40; ++i) bytes[i] = '\x55';
  const std::string path = file("damaged.mcap");
  test::write_bytes(path, bytes);
  auto bag = open_bag(path);
  expect_topics_of(*bag, read_manifest(file("lz4_nostats.manifest"), false));
  test::expect_format_error([&] { read_messages(*bag); }, path + ": byte " + std::to_string(chunk) + ": ");
}

TEST_F(Ros2Bags, McapTruncationIsRefusedWithTheByte) {
  for (const std::string name : {"zstd", "unchunked"}) {
    const std::string bytes = test::read_bytes(file(name + ".mcap"));
    expect_truncations_refused(bytes, mcap_record_offsets(bytes), 13, file("cut.mcap"));
  }
}

TEST_F(Ros2Bags, McapCorruptBytesAreRefusedOrRead) {
  for (const std::string name : {"zstd", "lz4", "plain", "zstd_nosummary"})
    expect_corruption_handled(test::read_bytes(file(name + ".mcap")), 9, file("damaged.mcap"));
}

TEST_F(Ros2Bags, SqliteBagInTwoFilesInTimestampOrder) {
  const auto expected = read_manifest(file("split.manifest"), false);
  ASSERT_EQ(expected.size(), 6u);
  for (const std::string& path : {file("split"), file("split/metadata.yaml")}) {
    auto bag = open_bag(path);
    EXPECT_EQ(bag->format_name(), "ros2-sqlite3");
    expect_topics_of(*bag, expected);
    EXPECT_EQ(read_messages(*bag), expected);
    EXPECT_DOUBLE_EQ(bag->fraction_done(), 1.0);
  }
  auto first = open_bag(file("split/split_0.db3"));
  EXPECT_EQ(read_messages(*first), std::vector<Message>(expected.begin(), expected.begin() + 4));
  // A message's location names the file inside the folder that holds it, and its row there.
  auto folder = open_bag(file("split"));
  std::vector<std::string> locations;
  for (BagMessage m; folder->next(m);) locations.push_back(folder->message_location(m));
  EXPECT_EQ(locations, (std::vector<std::string>{file("split/split_0.db3") + ": messages row 2", file("split/split_0.db3") + ": messages row 4",
                                                 file("split/split_0.db3") + ": messages row 1", file("split/split_0.db3") + ": messages row 3",
                                                 file("split/split_1.db3") + ": messages row 1", file("split/split_1.db3") + ": messages row 2"}));
}

TEST_F(Ros2Bags, McapBagInTwoFiles) {
  auto bag = open_bag(file("mcap_split"));
  EXPECT_EQ(bag->format_name(), "ros2-mcap");
  const auto expected = read_manifest(file("mcap_split.manifest"), false);
  expect_topics_of(*bag, expected);
  EXPECT_EQ(read_messages(*bag), expected);
  auto again = open_bag(file("mcap_split"));
  BagMessage m;
  ASSERT_TRUE(again->next(m));
  EXPECT_EQ(again->message_location(m).rfind(file("mcap_split/part_0.mcap") + ": byte ", 0), 0u) << again->message_location(m);
}

TEST_F(Ros2Bags, SqliteDamageIsRefusedNamingTheFile) {
  const std::string bytes = test::read_bytes(file("split/split_0.db3"));
  const std::string path = file("damaged.db3");
  for (std::size_t n = 0; n < bytes.size(); n += 509) {
    test::write_bytes(path, bytes.substr(0, n));
    const std::string error = read_error(path);
    EXPECT_EQ(error.rfind(path + ": ", 0), 0u) << "cut at " << n << ": " << (error.empty() ? "no error" : error);
  }
  expect_corruption_handled(bytes, 97, path);
}

TEST_F(Ros2Bags, MetadataProblemsNameTheLine) {
  const std::string folder = file("split");
  const std::string metadata = folder + "/metadata.yaml";
  const std::string original = test::read_bytes(metadata);
  std::string missing = original;
  missing.replace(missing.find("split_1.db3"), 11, "split_9.db3");
  test::write_bytes(metadata, missing);
  test::expect_format_error([&] { open_bag(folder); }, metadata + ": line 6: lists split_9.db3, which is not a file");
  std::string compressed = original;
  compressed.replace(compressed.find("compression_format: \"\""), 22, "compression_format: zstd");
  test::write_bytes(metadata, compressed);
  test::expect_format_error([&] { open_bag(folder); }, metadata + ": line 7: the bag is compressed (zstd)");
  test::write_bytes(metadata, original);
}

TEST_F(Ros2Bags, DetectionByMagicAndFolder) {
  EXPECT_EQ(detect_bag_format(file("zstd.mcap")), "ros2-mcap");
  EXPECT_EQ(detect_bag_format(file("split/split_0.db3")), "ros2-sqlite3");
  EXPECT_EQ(detect_bag_format(file("split")), "ros2-sqlite3");
  EXPECT_EQ(detect_bag_format(file("mcap_split")), "ros2-mcap");
  EXPECT_EQ(detect_bag_format(file("zstd.manifest")), std::nullopt);
  EXPECT_EQ(detect_bag_format(dir_->path().string()), std::nullopt);  // no metadata.yaml
  EXPECT_EQ(detect_bag_format(file("nothing-here")), std::nullopt);
  test::expect_format_error([&] { open_bag(file("zstd.manifest")); }, file("zstd.manifest") + ": not a ROS bag");
  test::expect_format_error([&] { open_bag(dir_->path().string()); }, "a folder without metadata.yaml is not a ROS 2 bag");
  test::write_bytes(file("text.bag"), "not a bag at all\n");
  test::expect_format_error([&] { open_bag(file("text.bag")); }, file("text.bag") + ": byte 0: expected '#ROSBAG V2.0'");
  test::write_bytes(file("old.bag"), "#ROSBAG V1.2\n" + std::string(100, '\0'));
  test::expect_format_error([&] { open_bag(file("old.bag")); }, "ROS bag version 1.2; imd reads version 2.0");
  test::write_bytes(file("text.mcap"), "not an mcap file\n");
  test::expect_format_error([&] { open_bag(file("text.mcap")); }, file("text.mcap") + ": byte 0: expected the MCAP magic");
  test::expect_format_error([&] { open_bag(file("nothing-here")); }, "no such file");
}

// The real recordings: the ROS 1 bag, its ROS 2 sqlite3 conversion and an MCAP recording.
constexpr const char* kTopic = "/event_camera/events";
constexpr const char* kType = "event_camera_msgs/EventPacket";

// The events[] of an EventPacket in ROS 1's layout (no alignment): header (seq, stamp,
// frame_id), height, width, seq, time_base, encoding, is_bigendian, then events.
std::vector<std::uint8_t> ros1_event_bytes(std::span<const std::uint8_t> m) {
  const std::string bytes(m.begin(), m.end());
  std::size_t at = 12;
  at += 4 + le32(bytes, at);  // frame_id
  at += 4 + 4 + 8 + 8;
  at += 4 + le32(bytes, at);  // encoding
  at += 1;
  const std::size_t n = le32(bytes, at);
  EXPECT_EQ(at + 4 + n, m.size());
  return {m.begin() + static_cast<std::ptrdiff_t>(at + 4), m.end()};
}

TEST(RealBags, Ros1EventCameraBag) {
  IMD_REQUIRE_DATA();
  const std::string path = test::data_file("rosbag_event_camera_evt3/test_events_1.bag");
  auto bag = open_bag(path);
  EXPECT_EQ(bag->format_name(), "ros1-bag");
  ASSERT_EQ(bag->topics().size(), 1u);
  EXPECT_EQ(bag->topics()[0].name, kTopic);
  EXPECT_EQ(bag->topics()[0].type, kType);
  EXPECT_EQ(bag->topics()[0].encoding, MessageEncoding::ros1);
  EXPECT_EQ(bag->topics()[0].message_count, 517u);
  EXPECT_EQ(bag->topics()[0].md5sum, "8a6101b351a64529ac77bd8b71074e52");  // what python3-rosbag reports
  EXPECT_TRUE(bag->topics()[0].definition.starts_with("# This message contains an array of events"));
  const auto messages = read_messages(*bag);
  ASSERT_EQ(messages.size(), 517u);
  // The conversion's metadata.yaml: its starting time and duration.
  EXPECT_EQ(messages.front().time_ns, 1675956550318916461);
  EXPECT_EQ(messages.back().time_ns, 1675956550318916461 + 2076072832);
}

TEST(RealBags, Ros2SqliteCopyHoldsTheSameMessages) {
  IMD_REQUIRE_DATA();
  auto ros1 = open_bag(test::data_file("rosbag_event_camera_evt3/test_events_1.bag"));
  const auto expected = read_messages(*ros1);
  for (const std::string& path : {test::data_file("rosbag_event_camera_evt3/test_events_1"),
                                 test::data_file("rosbag_event_camera_evt3/test_events_1/test_events_1.db3")}) {
    auto bag = open_bag(path);
    EXPECT_EQ(bag->format_name(), "ros2-sqlite3");
    ASSERT_EQ(bag->topics().size(), 1u);
    EXPECT_EQ(bag->topics()[0].name, kTopic);
    EXPECT_EQ(bag->topics()[0].type, kType);
    EXPECT_EQ(bag->topics()[0].encoding, MessageEncoding::cdr);
    EXPECT_EQ(bag->topics()[0].message_count, 517u);
    EXPECT_TRUE(bag->topics()[0].definition.starts_with("std_msgs/Header header\nuint32 height\n")) << bag->topics()[0].definition;
    const auto messages = read_messages(*bag);
    ASSERT_EQ(messages.size(), expected.size());
    for (std::size_t i = 0; i < messages.size(); ++i) {
      EXPECT_EQ(messages[i].time_ns, expected[i].time_ns) << i;
      // The sensor's words are the last bytes of both serialisations, after their uint32 count
      // (CDR little-endian: encapsulation 00 01).
      const auto events = ros1_event_bytes(expected[i].data);
      const auto& cdr = messages[i].data;
      ASSERT_GE(cdr.size(), events.size() + 8) << i;
      EXPECT_EQ(cdr[1], 1) << i;
      EXPECT_TRUE(std::equal(events.begin(), events.end(), cdr.end() - static_cast<std::ptrdiff_t>(events.size()))) << i;
      const std::string count(cdr.end() - static_cast<std::ptrdiff_t>(events.size()) - 4, cdr.end() - static_cast<std::ptrdiff_t>(events.size()));
      EXPECT_EQ(le32(count, 0), events.size()) << i;
    }
  }
}

TEST(RealBags, McapRecording) {
  IMD_REQUIRE_DATA();
  for (const std::string& path : {test::data_file("rosbag_event_camera_evt3/test_events_2"),
                                 test::data_file("rosbag_event_camera_evt3/test_events_2/test_events_2_0.mcap")}) {
    auto bag = open_bag(path);
    EXPECT_EQ(bag->format_name(), "ros2-mcap");
    ASSERT_EQ(bag->topics().size(), 1u);
    EXPECT_EQ(bag->topics()[0].name, kTopic);
    EXPECT_EQ(bag->topics()[0].type, kType);
    EXPECT_EQ(bag->topics()[0].encoding, MessageEncoding::cdr);
    EXPECT_EQ(bag->topics()[0].message_count, 100u);
    const auto messages = read_messages(*bag);
    ASSERT_EQ(messages.size(), 100u);
    // metadata.yaml's starting time and duration.
    EXPECT_EQ(messages.front().time_ns, 1744227144744197147);
    EXPECT_EQ(messages.back().time_ns, 1744227144744197147 + 990468399);
  }
}

}  // namespace imd::bag_container_test
