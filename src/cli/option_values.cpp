#include "cli/option_values.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <stdexcept>
#include <vector>

#include "cli/read_options.hpp"

namespace imd::cli {

namespace {

// Every range validator carries this name, which check_option_values looks for.
const char* const kRangeName = "imd-range";

// Whole numbers in full (4194240, not 4.19424e+06), others as %g.
std::string number_text(double v) {
  char text[32];
  if (v == std::floor(v) && std::abs(v) < 1e15) std::snprintf(text, sizeof text, "%.0f", v);
  else std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// The whole text as a finite number (strtod takes "nan", "inf" and hex too, so they are read
// and then refused by the range).
bool read_number(const std::string& text, double& v) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

std::string duration_text(std::int64_t us) {
  if (us != 0 && us % 1000000 == 0) return std::to_string(us / 1000000) + "s";
  if (us != 0 && us % 1000 == 0) return std::to_string(us / 1000) + "ms";
  return std::to_string(us) + "us";
}

CLI::Validator range_validator(std::function<std::string(std::string&)> check, const std::string& description) {
  CLI::Validator v(std::move(check), description, kRangeName);
  return v;
}

}  // namespace

CLI::Validator number_within(double lo, double hi, const std::string& unit) {
  const std::string range = "[" + number_text(lo) + ", " + number_text(hi) + "]" + (unit.empty() ? "" : " " + unit);
  return range_validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0;
        if (read_number(text, v) && std::isfinite(v) && v >= lo && v <= hi) return {};
        return "must be a number within " + range + ", got " + text;
      },
      range);
}

CLI::Validator integer_within(double lo, double hi) {
  const std::string range = "[" + number_text(lo) + ", " + number_text(hi) + "]";
  return range_validator(
      [lo, hi, range](std::string& text) -> std::string {
        static const std::regex whole(R"([+-]?[0-9]+)");
        double v = 0;
        if (std::regex_match(text, whole) && read_number(text, v) && v >= lo && v <= hi) return {};
        return "must be a whole number within " + range + ", got " + text;
      },
      range);
}

CLI::Validator integer_among(std::initializer_list<long long> values) {
  std::string list;
  for (const long long v : values) list += (list.empty() ? "" : ", ") + std::to_string(v);
  const std::vector<long long> allowed(values);
  return range_validator(
      [allowed, list](std::string& text) -> std::string {
        for (const long long v : allowed)
          if (text == std::to_string(v)) return {};
        return "must be one of " + list + ", got " + text;
      },
      "{" + list + "}");
}

CLI::Validator duration_within(std::int64_t lo_us, std::int64_t hi_us) {
  const std::string range = "[" + duration_text(lo_us) + ", " + duration_text(hi_us) + "]";
  return range_validator(
      [lo_us, hi_us, range](std::string& text) -> std::string {
        try {
          const std::int64_t us = parse_duration_us(text);
          if (us >= lo_us && us <= hi_us) return {};
        } catch (const std::invalid_argument&) {
        }
        return "must be a duration within " + range + " (e.g. 250ms, 1.5s; a bare number is us), got " + text;
      },
      range);
}

CLI::Option* add_duration_option(CLI::App& sub, const std::string& name, std::string& text, const std::string& help,
                                 std::int64_t lo_us, std::int64_t hi_us) {
  return sub.add_option(name, text, help)->type_name("DURATION")->check(duration_within(lo_us, hi_us));
}

void check_option_values(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_items_expected_max() == 0) continue;  // a flag
    const std::string full_type = option->get_type_name();
    const std::string type = full_type.substr(0, full_type.find(':'));
    if (type == "FLOAT" || type == "INT" || type == "UINT" || type == "DURATION") {
      try {
        option->get_validator(kRangeName);
      } catch (const CLI::OptionNotFound&) {
        throw std::logic_error(option->get_name() + " takes a number but has no range (src/cli/option_values.hpp)");
      }
    }
    // First, so that this is what an empty value is told whatever the option's other checks.
    option->transform(CLI::Validator(
        [](std::string& text) { return text.empty() ? std::string("an empty value (give one, or leave the option out)") : std::string(); },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands({})) check_option_values(*sub);
}

std::string option_value_refusal(CLI::Option& option, std::string value) {
  for (int i = 0;; ++i) {
    CLI::Validator* validator = nullptr;
    try {
      validator = option.get_validator(i);
    } catch (const CLI::OptionNotFound&) {
      return {};
    }
    if (std::string refusal = (*validator)(value); !refusal.empty()) return refusal;
  }
}

}  // namespace imd::cli
