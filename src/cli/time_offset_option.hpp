#pragma once
// --time-offset on the subcommands that read a motion log (train, run): the offset d between
// the log's clock and the events', log time + d = event time, as `imd align` finds it. A
// duration with an optional sign and unit like every time on the command line: "-37.2ms",
// "0.25s", "1500us"; a bare number is microseconds.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace imd::cli {

// Adds --time-offset, its text kept in `text` (checked as the line is parsed).
void add_time_offset_option(CLI::App& sub, std::string& text);

// Checks an option's text with parse_time_offset_us (imd simulate's --log-offset uses it too).
CLI::Validator time_offset_check();

// "-37.2ms" → -37200; "" → 0; throws std::invalid_argument for anything else or beyond ±1 h.
std::int64_t parse_time_offset_us(const std::string& text);

}  // namespace imd::cli
