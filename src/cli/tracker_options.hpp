#pragma once
// The tracking-stage parameters on a command line, shared by every subcommand that runs it.

#include <CLI/CLI.hpp>

#include "tracking/tracker_parameters.hpp"

namespace imd::cli {

void add_tracker_options(CLI::App& sub, TrackerParameters& p);

}  // namespace imd::cli
