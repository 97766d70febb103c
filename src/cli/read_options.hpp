#pragma once
// The reader options every subcommand that reads events shares: --from, --geometry, text time
// unit, the YARP codec settings, a bag's events topic and the reorder window.

#include <string>

#include <CLI/CLI.hpp>

#include "io/event_files.hpp"

namespace imd::cli {

struct ReadArgs {
  std::string from;
  std::string geometry;
  std::string text_time = "auto";
  std::string yarp_layout = "2017";
  unsigned yarp_channel = 0;
  double yarp_tick_ns = 80.0;
  unsigned yarp_timestamp_bits = 0;  // 0: the layout's own (24 for 2017, 30 for 24bit)
  std::string events_topic;          // a bag's; empty: its only events topic
  std::int64_t reorder_window_us = kDefaultReorderWindowUs;  // --reorder-window

  ReadOptions to_options() const;
};

void add_read_options(CLI::App& app, ReadArgs& args);

// "1.5s", "250ms", "1000us", "1000" (µs) → microseconds; throws std::invalid_argument for anything
// else: empty, negative, an exponent, beyond int64 microseconds.
std::int64_t parse_duration_us(const std::string& text);

}  // namespace imd::cli
