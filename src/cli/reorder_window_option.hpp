#pragma once
// --reorder-window on every subcommand that reads events: how far back in time an event may be
// (behind the latest so far) and still be put back in order and counted
// (io/reordering_stream.hpp). A duration like every time on the command line: "500us", "2ms";
// a bare number is microseconds; 0 is strict time order.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>

namespace imd::cli {

// Adds --reorder-window, parsed into `window_us` (which keeps its default when the option is absent).
void add_reorder_window_option(CLI::App& sub, std::int64_t& window_us);

// "500us" → 500, "2ms" → 2000, "0" → 0; throws std::invalid_argument naming the text when it is
// empty, not a duration, or beyond 1 s (io/reordering_stream.hpp's kMaxReorderWindowUs).
std::int64_t parse_reorder_window_us(const std::string& text);

}  // namespace imd::cli
