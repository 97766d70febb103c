#pragma once
// A ROS 2 bag folder: metadata.yaml beside the bag's files (.db3 or .mcap), which its
// `relative_file_paths` lists in recording order; read as one bag, file after file. Only that
// list and `compression_format` are read from metadata.yaml (a few lines of YAML, block or flow
// style); the topics and counts come from the files themselves.

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_topic_list.hpp"

namespace imd {

// The files metadata.yaml lists, resolved against the folder (or found beside it by their names
// alone, where older rosbag2 versions put the folder's name in front); throws FormatError naming
// metadata.yaml and the line.
std::vector<std::string> ros2_bag_files(const std::string& folder);

// "ros2-mcap" or "ros2-sqlite3", from metadata.yaml's storage_identifier or first file's
// extension; "ros2-sqlite3" when it says neither. Never throws.
std::string ros2_bag_storage(const std::string& folder);

class Ros2BagFolder : public BagReader {
 public:
  // Opens every file metadata.yaml lists; throws FormatError naming the file at fault.
  explicit Ros2BagFolder(std::string folder);

  const std::string& path() const override { return path_; }
  std::string format_name() const override { return files_.front()->format_name(); }
  const std::vector<BagTopic>& topics() const override { return topics_; }
  void select_topics(std::span<const std::size_t> topics) override;
  bool next(BagMessage& out) override;
  double fraction_done() const override;
  std::string message_location(const BagMessage& m) const override;

 private:
  std::string path_;
  std::vector<std::unique_ptr<BagReader>> files_;
  std::vector<std::vector<std::size_t>> folder_topic_;  // per file: its topic index -> ours
  std::vector<BagTopic> topics_;
  TopicSelection selection_;
  std::size_t current_ = 0;
};

}  // namespace imd
