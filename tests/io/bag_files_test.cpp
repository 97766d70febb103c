// Bags as event streams and motion logs: ROS 1 bags written by ROS's own Python tools
// (tests/io/write_test_bags.py) against the references the script writes beside them, and the
// event_camera driver's bags of $IMD_DATA_DIR against the counts event_camera_py's tests assert.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/bag/bag_event_stream.hpp"
#include "io/bag/bag_motion_logs.hpp"
#include "io/bag/bag_topic_choice.hpp"
#include "io/event_files.hpp"
#include "io/format_error.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

// The bags and references of write_test_bags.py, written once for all tests of this file.
const std::filesystem::path& python_bags() {
  static const test::TempDir dir;
  static const bool written = [] {
    const std::string script = (std::filesystem::path(__FILE__).parent_path() / "write_test_bags.py").string();
    return std::system(("/usr/bin/python3 " + script + " " + dir.path().string()).c_str()) == 0;
  }();
  EXPECT_TRUE(written) << "write_test_bags.py failed (python3-rosbag, python3-genpy, python3-sensor-msgs)";
  return dir.path();
}

std::vector<std::vector<double>> reference_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::vector<double> row;
    for (std::string f; fields >> f;) row.push_back(std::strtod(f.c_str(), nullptr));
    rows.push_back(row);
  }
  return rows;
}

TEST(BagFiles, PythonWrittenEventArrayMatchesItsReference) {
  const std::string bag = (python_bags() / "motion.bag").string();
  BagEventStream stream(bag, "", std::nullopt);
  EXPECT_EQ(stream.topic().name, "/dvs/events") << "the only event topic, chosen without being named";
  EXPECT_EQ(stream.info().geometry, (SensorGeometry{346, 260}));
  EXPECT_EQ(stream.clock_offset_us(), 0) << "EventArray events carry ROS time";
  const EventBuffer expected = test::read_reference_events((python_bags() / "events.txt").string());
  ASSERT_GT(expected.size(), 1000u);
  EXPECT_EQ(test::read_all(stream, 7), expected);
  // Through open_event_reader: detected as a bag, the topic named explicitly.
  ReadOptions options;
  options.events_topic = "/dvs/events";
  const auto reader = open_event_reader(bag, options);
  EXPECT_EQ(reader->info().format, "bag");
  EXPECT_EQ(test::read_all(*reader), expected);
}

TEST(BagFiles, PythonWrittenImuAndJointsMatchTheirReferences) {
  const std::vector<ImuSample> imu = read_bag_imu((python_bags() / "motion.bag").string());
  const auto imu_ref = reference_rows(python_bags() / "imu.txt");
  ASSERT_EQ(imu.size(), imu_ref.size());
  for (std::size_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i].t, static_cast<std::int64_t>(imu_ref[i][0])) << "sorted by header.stamp, sample " << i;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(imu[i].gyroscope[k], static_cast<float>(imu_ref[i][1 + k])) << i;
      EXPECT_EQ(imu[i].accelerometer[k], static_cast<float>(imu_ref[i][4 + k])) << i;
    }
  }
  std::vector<std::string> names;
  const std::vector<JointSample> joints = read_bag_joints((python_bags() / "motion.bag").string(), "/joint_states", &names);
  EXPECT_EQ(names, (std::vector<std::string>{"neck_pitch", "neck_roll", "neck_yaw", "eyes_tilt"}));
  const auto joints_ref = reference_rows(python_bags() / "joints.txt");
  ASSERT_EQ(joints.size(), joints_ref.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    EXPECT_EQ(joints[i].t, static_cast<std::int64_t>(joints_ref[i][0])) << i;
    EXPECT_EQ(joints[i].q, std::vector<double>(joints_ref[i].begin() + 1, joints_ref[i].end())) << "in the first message's order, " << i;
  }
}

TEST(BagFiles, TopicChoiceNamesTheCandidates) {
  const std::string two = (python_bags() / "two_event_topics.bag").string();
  test::expect_format_error([&] { BagEventStream(two, "", std::nullopt); },
                            two + ": 2 topics of events: /left/events (dvs_msgs/EventArray), /right/events (dvs_msgs/EventArray) (name one)");
  EXPECT_EQ(BagEventStream(two, "/right/events", std::nullopt).topic().name, "/right/events");
  test::expect_format_error([&] { BagEventStream(two, "/middle/events", std::nullopt); }, two + ": no topic /middle/events; its topics: /left/events");
  test::expect_format_error([&] { read_bag_imu(two); }, two + ": no topic of IMU (sensor_msgs/Imu); its topics: /left/events");
  const std::string motion = (python_bags() / "motion.bag").string();
  test::expect_format_error([&] { read_bag_joints(motion, "/imu"); }, motion + ": topic /imu is sensor_msgs/Imu, not joints (sensor_msgs/JointState)");
}

TEST(BagFiles, SensorSizeFromTheCallerWhereMessagesLackItAndEventsOutsideIt) {
  const std::string no_size = (python_bags() / "no_size.bag").string();
  test::expect_format_error([&] { BagEventStream(no_size, "", std::nullopt); },
                            "dvs_msgs/EventArray gives no sensor size (width 0, height 0): give the geometry");
  BagEventStream sized(no_size, "", SensorGeometry{32, 24});
  EXPECT_EQ(test::read_all(sized), (EventBuffer{make_event(2000000, 3, 1, 1), make_event(2000001, 20, 1, 1)}));
  const std::string outside = (python_bags() / "outside.bag").string();
  test::expect_format_error([&] { test::read_all(*open_event_reader(outside)); }, "event at (8, 1) is outside the 8x8 sensor");
  try {
    test::read_all(*open_event_reader(outside));
  } catch (const FormatError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(outside + ": byte ", 0), 0u) << "the message's byte: " << e.what();
  }
}

// The event_camera driver's bags: what event_camera_py's tests assert of them.
struct UpstreamCounts {
  std::uint64_t off = 0, on = 0, triggers_value_0 = 0, triggers_value_1 = 0;
  std::uint64_t sum_of_times = 0;  // µs, wrapping like upstream's unsigned sums
  std::int64_t first_time = 0;
  EventBuffer events;  // sensor time
};

UpstreamCounts decode_sensor_time(const std::string& path) {
  const std::unique_ptr<BagReader> bag = open_bag(path);
  const std::size_t topic = choose_topic(*bag, "/event_camera/events", kEventMessageTypes, "events");
  bag->select_topics(std::span<const std::size_t>(&topic, 1));
  EventPacketDecoder decoder;
  UpstreamCounts c;
  std::vector<TriggerEvent> triggers;
  BagMessage m;
  while (bag->next(m)) {
    const MessageSource source{path, m.file_offset};
    decoder.decode(decode_event_packet(m.data, bag->topics()[topic].encoding, source), source, c.events, triggers);
  }
  for (const Event& e : c.events) (e.p ? c.on : c.off) += 1;
  for (const TriggerEvent& t : triggers) (t.value ? c.triggers_value_1 : c.triggers_value_0) += 1;
  c.first_time = c.events.front().t;
  for (const Event& e : c.events) c.sum_of_times += static_cast<std::uint64_t>(e.t);
  for (const TriggerEvent& t : triggers) c.sum_of_times += static_cast<std::uint64_t>(t.t);
  return c;
}

TEST(BagFiles, EventCameraEvt3BagsReproduceUpstreamCounts) {
  IMD_REQUIRE_DATA();
  const std::string ros1 = test::data_file("rosbag_event_camera_evt3/test_events_1.bag");
  const std::string ros2 = test::data_file("rosbag_event_camera_evt3/test_events_1/test_events_1.db3");
  const UpstreamCounts a = decode_sensor_time(ros1), b = decode_sensor_time(ros2);
  for (const UpstreamCounts* c : {&a, &b}) {
    EXPECT_EQ(c->off, 218291u);
    EXPECT_EQ(c->on, 125183u);
    // Upstream's counter calls edge value 0 "rising" and asserts 2,078 of them; its check of
    // the other edge compares the first count again, so 2,078 there was never tested: the
    // bag holds 2,079 edges of value 1 (and every trigger's time is in the asserted sum).
    EXPECT_EQ(c->triggers_value_0, 2078u);
    EXPECT_EQ(c->triggers_value_1, 2079u);
    EXPECT_EQ(c->sum_of_times, 2885601049874u) << "events' and triggers' sensor times";
    EXPECT_EQ(c->first_time, 7139845) << "upstream's first sensor time";
  }
  EXPECT_EQ(a.events, b.events) << "the ROS 1 and ROS 2 copies hold the same events";
  // As a stream: ROS time, one offset from the first packet's stamp (1675956550.318678998 s).
  BagEventStream stream(ros1, "", std::nullopt);
  EXPECT_EQ(stream.info().geometry, (SensorGeometry{640, 480}));
  EventBuffer events = test::read_all(stream);
  EXPECT_EQ(stream.clock_offset_us(), 1675956550318678 - 7139845);
  EXPECT_EQ(stream.triggers_seen(), 4157u);
  for (Event& e : events) e.t -= stream.clock_offset_us();
  EXPECT_EQ(events, a.events);
  const EventBuffer from_ros1 = test::read_all(*open_event_reader(ros1));
  EXPECT_EQ(test::read_all(*open_event_reader(ros2)), from_ros1) << ".db3 and .bag";
  EXPECT_EQ(test::read_all(*open_event_reader(test::data_file("rosbag_event_camera_evt3/test_events_1"))), from_ros1)
      << "the ROS 2 folder";
}

TEST(BagFiles, EventCameraLibcaerMcapReproducesUpstreamCounts) {
  IMD_REQUIRE_DATA();
  const std::string mcap = test::data_file("rosbag_event_camera_evt3/test_events_2/test_events_2_0.mcap");
  const UpstreamCounts c = decode_sensor_time(mcap);
  EXPECT_EQ(c.off, 360223u);
  EXPECT_EQ(c.on, 211043u);
  EXPECT_EQ(c.triggers_value_0 + c.triggers_value_1, 0u);
  EXPECT_EQ(c.first_time, 1744227144732712) << "upstream's first sensor time";
  // Upstream's sum, 335,555,680,277, is of the times counted from that first one.
  std::uint64_t sum = 0;
  for (const Event& e : c.events) sum += static_cast<std::uint64_t>(e.t - c.first_time);
  EXPECT_EQ(sum, 335555680277u);
  BagEventStream stream(mcap, "", std::nullopt);
  EXPECT_EQ(stream.info().geometry, (SensorGeometry{346, 260}));
  EXPECT_EQ(test::read_all(stream).size(), c.events.size()) << "in time order as a stream";
}

}  // namespace
}  // namespace imd
