#pragma once
// The corner-stage parameters on a command line, shared by every subcommand that runs it.

#include <string>

#include <CLI/CLI.hpp>

#include "corners/harris_parameters.hpp"

namespace imd::cli {

struct HarrisArgs {
  HarrisParameters parameters;
  std::string preset;  // "paper": l = 5, q = 2l, applied over the individual options
  HarrisParameters resolved() const;
};

void add_harris_options(CLI::App& sub, HarrisArgs& args);

}  // namespace imd::cli
