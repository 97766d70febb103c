#include "cli/read_options.hpp"
#include "cli/bag_topic_options.hpp"
#include "cli/option_values.hpp"
#include "cli/reorder_window_option.hpp"

#include <cmath>
#include <cstdlib>
#include <regex>
#include <stdexcept>

namespace imd::cli {

void add_read_options(CLI::App& app, ReadArgs& a) {
  app.add_option("--from", a.from, std::string("input format, instead of detecting it: ") + format_names_help());
  app.add_option("--geometry", a.geometry, "sensor size WIDTHxHEIGHT, for files that lack or misstate it");
  app.add_option("--text-time", a.text_time, "time unit of text input: auto, us or s")
      ->check(CLI::IsMember({"auto", "us", "s"}));
  app.add_option("--yarp-layout", a.yarp_layout, "YARP address layout: 2017 or 24bit")
      ->check(CLI::IsMember({"2017", "24bit"}));
  app.add_option("--yarp-channel", a.yarp_channel, "YARP camera channel: 0 left, 1 right")->check(integer_within(0, 1));
  app.add_option("--yarp-tick-ns", a.yarp_tick_ns, "YARP timestamp tick in ns (80 ATIS, 128 DVS)")
      ->check(number_within(0.001, 1e6, "ns"));
  app.add_option("--yarp-timestamp-bits", a.yarp_timestamp_bits, "YARP timestamp width before it wraps (default 24 for 2017, 30 for 24bit)")
      ->check(integer_within(8, 31));
  add_events_topic_option(app, a.events_topic);
  add_reorder_window_option(app, a.reorder_window_us);
}

ReadOptions ReadArgs::to_options() const {
  ReadOptions o;
  if (!from.empty()) o.format = parse_format_name(from);
  if (!geometry.empty()) o.geometry = parse_geometry(geometry);
  o.text_time = parse_text_time_unit(text_time);
  o.yarp.layout = parse_yarp_layout(yarp_layout);
  o.yarp.channel = yarp_channel;
  o.yarp.tick_ns = yarp_tick_ns;
  o.yarp.timestamp_bits = imd::yarp_timestamp_bits(o.yarp.layout, yarp_timestamp_bits);
  o.events_topic = events_topic;
  o.reorder_window_us = reorder_window_us;
  return o;
}

std::int64_t parse_duration_us(const std::string& text) {
  static const std::regex form(R"(([0-9]+(?:\.[0-9]*)?)\s*(us|ms|s)?)");
  std::smatch m;
  if (!std::regex_match(text, m, form))
    throw std::invalid_argument("time \"" + text + "\" is not a number with an optional unit (us, ms, s)");
  const double scale = m[2] == "s" ? 1e6 : m[2] == "ms" ? 1e3 : 1.0;
  // strtod saturates where stod would throw out_of_range; int64 us hold some 292,000 years.
  const double us = std::strtod(m[1].str().c_str(), nullptr) * scale;
  if (!(us < 9.2e18)) throw std::invalid_argument("time \"" + text + "\" is beyond the int64 microseconds of a timestamp");
  return static_cast<std::int64_t>(std::llround(us));
}

}  // namespace imd::cli
