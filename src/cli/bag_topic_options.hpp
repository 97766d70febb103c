#pragma once
// --events-topic, --imu-topic and --joints-topic: which topics of a ROS bag hold the events and
// the motion.

#include <string>

#include <CLI/CLI.hpp>

#include "io/recording.hpp"

namespace imd::cli {

// --events-topic alone, for subcommands that read events but no motion log.
void add_events_topic_option(CLI::App& app, std::string& topic);
// All three, for subcommands that take a recording.
void add_bag_topic_options(CLI::App& app, BagTopics& topics);

}  // namespace imd::cli
