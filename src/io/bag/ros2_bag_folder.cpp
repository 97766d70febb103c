#include "io/bag/ros2_bag_folder.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "io/format_error.hpp"

namespace imd {
namespace {

namespace fs = std::filesystem;

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// A YAML scalar without its quotes ('it''s', "a \"b\"").
std::string unquote(std::string_view s) {
  s = trim(s);
  if (s.size() >= 2 && s.front() == '\'' && s.back() == '\'') {
    std::string out;
    for (std::size_t i = 1; i + 1 < s.size(); ++i) {
      out += s[i];
      if (s[i] == '\'' && s[i + 1] == '\'') ++i;
    }
    return out;
  }
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') {
    std::string out;
    for (std::size_t i = 1; i + 1 < s.size(); ++i) {
      if (s[i] == '\\' && i + 2 < s.size()) ++i;
      out += s[i];
    }
    return out;
  }
  return std::string(s);
}

std::size_t indent_of(std::string_view line) {
  std::size_t n = 0;
  while (n < line.size() && line[n] == ' ') ++n;
  return n;
}

struct Metadata {
  std::vector<std::string> files;
  std::vector<std::size_t> file_lines;
  std::string storage;
};

Metadata read_metadata(const std::string& folder) {
  const std::string path = (fs::path(folder) / "metadata.yaml").string();
  std::ifstream in(path);
  if (!in) throw FormatError::in_file(path, "cannot open");
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  Metadata m;
  bool listed = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view content = trim(lines[i]);
    const auto value_of = [&](std::string_view key) { return trim(content.substr(key.size())); };
    if (content.starts_with("storage_identifier:")) m.storage = unquote(value_of("storage_identifier:"));
    if (content.starts_with("compression_format:")) {
      const std::string compression = unquote(value_of("compression_format:"));
      if (!compression.empty())
        throw FormatError::at_line(path, i + 1, "the bag is compressed (" + compression + "); imd reads uncompressed bags (`ros2 bag convert` decompresses one)");
    }
    if (!content.starts_with("relative_file_paths:")) continue;
    listed = true;
    std::string_view rest = value_of("relative_file_paths:");
    if (!rest.empty()) {
      // Flow style: [a, b], possibly over several lines.
      std::string flow(rest);
      const std::size_t first = i;
      while (flow.find(']') == std::string::npos && i + 1 < lines.size()) flow += " " + lines[++i];
      if (flow.front() != '[' || flow.find(']') == std::string::npos)
        throw FormatError::at_line(path, first + 1, "expected a list of files after relative_file_paths:");
      std::string_view items(flow);
      items = items.substr(1, items.find(']') - 1);
      while (!trim(items).empty()) {
        const std::size_t comma = items.find(',');
        const std::string item = unquote(items.substr(0, comma));
        if (!item.empty()) {
          m.files.push_back(item);
          m.file_lines.push_back(first + 1);
        }
        if (comma == std::string_view::npos) break;
        items.remove_prefix(comma + 1);
      }
      continue;
    }
    // Block style: "- file" lines, at the key's indentation or deeper.
    const std::size_t key_indent = indent_of(lines[i]);
    while (i + 1 < lines.size()) {
      const std::string_view next = trim(lines[i + 1]);
      if (next.empty()) {
        ++i;
        continue;
      }
      if (indent_of(lines[i + 1]) < key_indent || !(next == "-" || next.starts_with("- "))) break;
      ++i;
      m.files.push_back(unquote(next.substr(1)));
      m.file_lines.push_back(i + 1);
    }
  }
  if (!listed) throw FormatError::in_file(path, "no relative_file_paths: (expected the list of the bag's files)");
  if (m.files.empty()) throw FormatError::in_file(path, "relative_file_paths lists no file");
  return m;
}

}  // namespace

std::vector<std::string> ros2_bag_files(const std::string& folder) {
  const Metadata m = read_metadata(folder);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < m.files.size(); ++i) {
    std::error_code ec;
    const fs::path listed = fs::path(folder) / m.files[i];
    const fs::path beside = fs::path(folder) / fs::path(m.files[i]).filename();
    if (fs::is_regular_file(listed, ec)) {
      files.push_back(listed.string());
    } else if (fs::is_regular_file(beside, ec)) {
      files.push_back(beside.string());
    } else {
      throw FormatError::at_line((fs::path(folder) / "metadata.yaml").string(), m.file_lines[i],
                                 "lists " + m.files[i] + ", which is not a file in " + folder);
    }
  }
  return files;
}

std::string ros2_bag_storage(const std::string& folder) {
  try {
    const Metadata m = read_metadata(folder);
    if (m.storage == "mcap" || (m.storage.empty() && fs::path(m.files.front()).extension() == ".mcap")) return "ros2-mcap";
  } catch (const FormatError&) {
  }
  return "ros2-sqlite3";
}

Ros2BagFolder::Ros2BagFolder(std::string folder) : path_(std::move(folder)) {
  for (const std::string& file : ros2_bag_files(path_)) {
    auto reader = open_bag(file);
    if (!reader->format_name().starts_with("ros2-"))
      throw FormatError::in_file(file, "a " + reader->format_name() + " file inside a ROS 2 bag folder (expected .db3 or .mcap)");
    std::vector<std::size_t> map;
    for (const BagTopic& t : reader->topics()) map.push_back(merge_topic(topics_, t));
    folder_topic_.push_back(std::move(map));
    files_.push_back(std::move(reader));
  }
  selection_.reset(topics_.size());
}

void Ros2BagFolder::select_topics(std::span<const std::size_t> topics) {
  selection_.select(topics);
  for (std::size_t f = 0; f < files_.size(); ++f) {
    std::vector<std::size_t> chosen;
    for (std::size_t t = 0; t < folder_topic_[f].size(); ++t)
      if (selection_[folder_topic_[f][t]]) chosen.push_back(t);
    files_[f]->select_topics(chosen);
  }
}

bool Ros2BagFolder::next(BagMessage& out) {
  for (; current_ < files_.size(); ++current_) {
    if (files_[current_]->next(out)) {
      out.topic = folder_topic_[current_][out.topic];
      return true;
    }
  }
  return false;
}

std::string Ros2BagFolder::message_location(const BagMessage& m) const {
  return files_[std::min(current_, files_.size() - 1)]->message_location(m);
}

double Ros2BagFolder::fraction_done() const {
  if (current_ >= files_.size()) return 1.0;
  return (static_cast<double>(current_) + files_[current_]->fraction_done()) / static_cast<double>(files_.size());
}

}  // namespace imd
