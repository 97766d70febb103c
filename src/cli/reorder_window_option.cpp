#include "cli/reorder_window_option.hpp"

#include <stdexcept>

#include "cli/read_options.hpp"
#include "io/reordering_stream.hpp"

namespace imd::cli {

std::int64_t parse_reorder_window_us(const std::string& text) {
  if (text.empty()) throw std::invalid_argument("reorder window is empty (expected a duration such as 500us, or 0 for strict order)");
  std::int64_t us = 0;
  try {
    us = parse_duration_us(text);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument("reorder window \"" + text + "\" is not a non-negative number with an optional unit (us, ms, s), e.g. 500us");
  }
  if (us < 0 || us > kMaxReorderWindowUs) throw std::invalid_argument("reorder window \"" + text + "\" exceeds 1s");
  return us;
}

void add_reorder_window_option(CLI::App& sub, std::int64_t& window_us) {
  const CLI::Validator check(
      [](std::string& value) -> std::string {
        try {
          parse_reorder_window_us(value);
        } catch (const std::invalid_argument& e) {
          return e.what();
        }
        return {};
      },
      "DURATION");
  sub.add_option_function<std::string>(
         "--reorder-window", [&window_us](const std::string& text) { window_us = parse_reorder_window_us(text); },
         "events up to this far back in time (behind the latest so far) are put back in order and counted; further back is "
         "refused; 0: strict order; e.g. 2ms, a bare number is us (default " +
             std::to_string(kDefaultReorderWindowUs) + "us, at most 1s)")
      ->check(check);
}

}  // namespace imd::cli
