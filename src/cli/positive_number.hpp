#pragma once
// An option that must be a positive number. CLI11's own check says "not in range 0.000000 to
// 1797693134862315708145274237317043567980...", which tells a user nothing.

#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace imd::cli {

inline CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || v <= 0) return "must be a positive number, got " + text;
        return {};
      },
      "POSITIVE");
}

}  // namespace imd::cli
