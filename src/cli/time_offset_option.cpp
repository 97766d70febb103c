#include "cli/time_offset_option.hpp"

#include <stdexcept>

#include "cli/read_options.hpp"

namespace imd::cli {

std::int64_t parse_time_offset_us(const std::string& text) {
  if (text.empty()) return 0;
  const bool negative = text[0] == '-';
  const std::string magnitude = text[0] == '-' || text[0] == '+' ? text.substr(1) : text;
  std::int64_t us = 0;
  try {
    us = parse_duration_us(magnitude);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("time offset \"" + text + "\" is not a signed number with an optional unit (us, ms, s), e.g. -37.2ms");
  }
  if (us > 3600LL * 1000000) throw std::invalid_argument("time offset \"" + text + "\" exceeds an hour");
  return negative ? -us : us;
}

CLI::Validator time_offset_check() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        try {
          parse_time_offset_us(value);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "OFFSET");
}

void add_time_offset_option(CLI::App& sub, std::string& text) {
  sub.add_option("--time-offset", text,
                 "the motion log's clock against the events': log time + this = event time (imd align finds it), e.g. "
                 "--time-offset=-37.2ms; a bare number is us (default 0)")
      ->check(time_offset_check());
}

}  // namespace imd::cli
