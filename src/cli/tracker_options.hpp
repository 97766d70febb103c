#pragma once
// The tracking-stage parameters on a command line, shared by every subcommand that runs it.
// `--preset paper` (see harris_options.hpp) turns imd's tracking additions off, except those
// given explicitly.

#include <CLI/CLI.hpp>

#include "tracking/tracker_parameters.hpp"

namespace imd::cli {

struct TrackerArgs {
  TrackerParameters parameters;
  const CLI::App* app = nullptr;
  TrackerParameters resolved(bool paper) const;
};

void add_tracker_options(CLI::App& sub, TrackerArgs& args);

}  // namespace imd::cli
