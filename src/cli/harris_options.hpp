#pragma once
// The corner-stage parameters on a command line, shared by every subcommand that runs it.

#include <string>

#include <CLI/CLI.hpp>

#include "corners/harris_parameters.hpp"

namespace imd::cli {

struct HarrisArgs {
  HarrisParameters parameters;
  // "paper": the paper's method in every stage (here l = 5, q = 2l; the tracking, training and
  // classification options read it too); options given explicitly win over it. "imd": imd's defaults.
  std::string preset = "imd";
  const CLI::App* app = nullptr;
  bool paper() const { return preset == "paper"; }
  HarrisParameters resolved() const;
};

void add_harris_options(CLI::App& sub, HarrisArgs& args);

}  // namespace imd::cli
