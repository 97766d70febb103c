#include "io/bag/bag_reader.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "io/bag/mcap_reader.hpp"
#include "io/bag/ros1_bag_reader.hpp"
#include "io/bag/ros2_bag_folder.hpp"
#include "io/bag/ros2_sqlite_reader.hpp"
#include "io/format_error.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;

// A metadata.yaml names its folder.
bool is_metadata_file(const fs::path& p) { return p.filename() == "metadata.yaml"; }
fs::path folder_of(const fs::path& metadata) { return metadata.has_parent_path() ? metadata.parent_path() : fs::path("."); }

}  // namespace

std::optional<std::string> detect_bag_format(const std::string& path) {
  std::error_code ec;
  const fs::path p(path);
  if (fs::is_directory(p, ec)) {
    if (!fs::is_regular_file(p / "metadata.yaml", ec)) return std::nullopt;
    return ros2_bag_storage(path);
  }
  if (!fs::is_regular_file(p, ec)) return std::nullopt;
  if (is_metadata_file(p)) return ros2_bag_storage(folder_of(p).string());
  std::array<char, 16> head{};
  std::ifstream in(path, std::ios::binary);
  in.read(head.data(), head.size());
  const std::string_view seen(head.data(), static_cast<std::size_t>(in.gcount()));
  if (seen.starts_with("#ROSBAG V")) return "ros1-bag";
  if (seen.starts_with(std::string_view("\x89MCAP0\r\n", 8))) return "ros2-mcap";
  if (seen == std::string_view("SQLite format 3\0", 16)) return "ros2-sqlite3";
  return std::nullopt;
}

std::unique_ptr<BagReader> open_bag(const std::string& path) {
  const std::optional<std::string> format = detect_bag_format(path);
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec)) {
    if (!format) throw FormatError::in_file(path, "a folder without metadata.yaml is not a ROS 2 bag");
    return std::make_unique<Ros2BagFolder>(path);
  }
  if (format && is_metadata_file(p)) return std::make_unique<Ros2BagFolder>(folder_of(p).string());
  // Without its magic bytes, a file named like a bag gets its own reader's error at byte 0.
  const std::string extension = p.extension().string();
  if (format == "ros1-bag" || (!format && extension == ".bag")) return std::make_unique<Ros1BagReader>(path);
  if (format == "ros2-mcap" || (!format && extension == ".mcap")) return std::make_unique<McapReader>(path);
  if (format == "ros2-sqlite3" || (!format && extension == ".db3")) return std::make_unique<Ros2SqliteReader>(path);
  if (!fs::exists(p, ec)) throw FormatError::in_file(path, "cannot open: no such file or folder");
  throw FormatError::in_file(path, "not a ROS bag (expected a ROS 1 .bag, a ROS 2 bag folder with metadata.yaml, a .db3 or an .mcap file)");
}

}  // namespace imd
