#include "cli/bag_topic_options.hpp"

namespace imd::cli {

namespace {

// An empty name would silently mean "the only one"; leaving the option out says that.
const CLI::Validator topic_name([](std::string& name) { return name.empty() ? std::string("a topic name, not empty") : std::string(); },
                                "TOPIC");

}  // namespace

void add_events_topic_option(CLI::App& app, std::string& topic) {
  app.add_option("--events-topic", topic,
                 "a bag's events topic (dvs_msgs/EventArray, prophesee_event_msgs/EventArray or event_camera_msgs/EventPacket); "
                 "default: the bag's only one")
      ->check(topic_name);
}

void add_bag_topic_options(CLI::App& app, BagTopics& topics) {
  add_events_topic_option(app, topics.events);
  app.add_option("--imu-topic", topics.imu, "a bag's sensor_msgs/Imu topic; default: the bag's only one")->check(topic_name);
  app.add_option("--joints-topic", topics.joints, "a bag's sensor_msgs/JointState topic; default: the bag's only one")->check(topic_name);
}

}  // namespace imd::cli
