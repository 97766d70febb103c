#include "io/bag/bag_motion_logs.hpp"

#include <algorithm>
#include <numbers>

#include "io/bag/bag_reader.hpp"
#include "io/bag/bag_topic_choice.hpp"
#include "io/bag/ros_messages.hpp"
#include "io/format_error.hpp"

namespace imd {

namespace {

// Calls decode(payload, encoding, source) for every message of the chosen topic of `type`.
template <typename Decode>
void for_each_message(const std::string& path, const std::string& topic, const char* type, const std::string& what,
                      Decode&& decode) {
  const std::unique_ptr<BagReader> reader = open_bag(path);
  const char* const types[] = {type};
  const std::size_t index = choose_topic(*reader, topic, types, what);
  reader->select_topics(std::span<const std::size_t>(&index, 1));
  const MessageEncoding encoding = reader->topics()[index].encoding;
  BagMessage m;
  std::size_t n = 0;
  while (reader->next(m)) {
    decode(m.data, encoding, MessageSource{reader->path(), m.file_offset});
    ++n;
  }
  if (n == 0) throw FormatError::in_file(path, "topic " + reader->topics()[index].name + " has no messages");
}

template <typename Sample>
void sort_by_time(std::vector<Sample>& samples) {
  std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) { return a.t < b.t; });
}

}  // namespace

std::vector<ImuSample> read_bag_imu(const std::string& path, const std::string& topic) {
  std::vector<ImuSample> samples;
  for_each_message(path, topic, kImu, "IMU", [&](auto data, MessageEncoding encoding, const MessageSource& source) {
    samples.push_back(decode_imu(data, encoding, source));
  });
  sort_by_time(samples);
  return samples;
}

std::vector<JointSample> read_bag_joints(const std::string& path, const std::string& topic, std::vector<std::string>* names) {
  std::vector<JointSample> samples;
  std::vector<std::string> order;  // the first message's names
  std::vector<std::size_t> column;  // where each of `order` is in the current message
  constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;
  for_each_message(path, topic, kJointState, "joints", [&](auto data, MessageEncoding encoding, const MessageSource& source) {
    const JointStateMessage m = decode_joint_state(data, encoding, source);
    const auto fail = [&](const std::string& what) {
      throw FormatError::at_byte(source.path, source.offset, std::string(kJointState) + " field name: " + what);
    };
    if (samples.empty()) {
      if (m.position.empty()) fail("no positions (expected at least one joint)");
      order = m.names;
    }
    const std::size_t joints = samples.empty() ? m.position.size() : samples.front().q.size();
    if (m.position.size() != joints || m.names.size() != order.size())
      fail(std::to_string(m.position.size()) + " joints named " + std::to_string(m.names.size()) + " times, the first message " +
           std::to_string(joints) + " named " + std::to_string(order.size()) + " times");
    column.resize(joints);
    for (std::size_t j = 0; j < joints; ++j) {
      if (order.empty()) {
        column[j] = j;
        continue;
      }
      const auto it = std::find(m.names.begin(), m.names.end(), order[j]);
      if (it == m.names.end()) fail("no joint \"" + order[j] + "\" (the first message's joints are expected in every one)");
      column[j] = static_cast<std::size_t>(it - m.names.begin());
    }
    JointSample s;
    s.t = ros_time_us(m.header.stamp_ns);
    s.q.reserve(joints);
    for (std::size_t j = 0; j < joints; ++j) s.q.push_back(m.position[column[j]] * kDegreesPerRadian);
    samples.push_back(std::move(s));
  });
  sort_by_time(samples);
  if (names) *names = order;
  return samples;
}

}  // namespace imd
