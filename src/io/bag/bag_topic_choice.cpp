#include "io/bag/bag_topic_choice.hpp"

#include <algorithm>
#include <vector>

#include "io/format_error.hpp"

namespace imd {

namespace {

std::string listed(const std::vector<BagTopic>& topics, const std::vector<std::size_t>& which) {
  std::string s;
  for (const std::size_t i : which) s += (s.empty() ? "" : ", ") + topics[i].name + " (" + topics[i].type + ")";
  return s.empty() ? "none" : s;
}

}  // namespace

std::size_t choose_topic(const BagReader& reader, const std::string& requested, std::span<const char* const> types,
                         const std::string& what) {
  const std::vector<BagTopic>& topics = reader.topics();
  const auto wanted = [&](const BagTopic& t) { return std::any_of(types.begin(), types.end(), [&](const char* n) { return t.type == n; }); };
  std::string type_list;
  for (const char* n : types) type_list += (type_list.empty() ? "" : ", ") + std::string(n);
  std::vector<std::size_t> all, candidates;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    all.push_back(i);
    if (wanted(topics[i])) candidates.push_back(i);
  }
  if (!requested.empty()) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (topics[i].name != requested) continue;
      if (!wanted(topics[i]))
        throw FormatError::in_file(reader.path(), "topic " + requested + " is " + topics[i].type + ", not " + what + " (" + type_list + ")");
      return i;
    }
    throw FormatError::in_file(reader.path(), "no topic " + requested + "; its topics: " + listed(topics, all));
  }
  if (candidates.size() == 1) return candidates.front();
  if (candidates.empty())
    throw FormatError::in_file(reader.path(), "no topic of " + what + " (" + type_list + "); its topics: " + listed(topics, all));
  throw FormatError::in_file(reader.path(), std::to_string(candidates.size()) + " topics of " + what + ": " +
                                                listed(topics, candidates) + " (name one)");
}

}  // namespace imd
