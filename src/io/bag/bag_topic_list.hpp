#pragma once
// What the bag readers share about topics: one BagTopic per topic name and type, however many
// connections (ROS 1) or channels (MCAP) or files carry it, and the selection of next().

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/bag/bag_reader.hpp"

namespace imd {

// The index of the topic with t's name, type and encoding in `topics`, added when new; its
// message count is added to the one there.
inline std::size_t merge_topic(std::vector<BagTopic>& topics, const BagTopic& t) {
  for (std::size_t i = 0; i < topics.size(); ++i) {
    if (topics[i].name == t.name && topics[i].type == t.type && topics[i].encoding == t.encoding) {
      topics[i].message_count += t.message_count;
      if (topics[i].md5sum.empty()) topics[i].md5sum = t.md5sum;
      if (topics[i].definition.empty()) topics[i].definition = t.definition;
      return i;
    }
  }
  topics.push_back(t);
  return topics.size() - 1;
}

// ROS 2's "pkg/msg/Type" as "pkg/Type"; other names unchanged.
inline std::string ros1_style_type(std::string_view type) {
  const std::size_t slash = type.find("/msg/");
  if (slash == std::string_view::npos) return std::string(type);
  return std::string(type.substr(0, slash)) + "/" + std::string(type.substr(slash + 5));
}

// Which topics next() delivers: all until select() is called.
class TopicSelection {
 public:
  void reset(std::size_t topic_count) { selected_.assign(topic_count, true); }
  // Throws std::out_of_range for an index that is not a topic.
  void select(std::span<const std::size_t> topics) {
    std::vector<bool> chosen(selected_.size(), false);
    for (const std::size_t t : topics) {
      if (t >= chosen.size()) throw std::out_of_range("bag topic " + std::to_string(t) + " does not exist (" + std::to_string(chosen.size()) + " topics)");
      chosen[t] = true;
    }
    selected_ = std::move(chosen);
  }
  bool operator[](std::size_t topic) const { return selected_[topic]; }

 private:
  std::vector<bool> selected_;
};

}  // namespace imd
