#pragma once
// The velocity-source options on a command line, shared by the subcommands that read a robot's
// velocity (train, run).

#include <string>

#include <CLI/CLI.hpp>

#include "egomotion/adaptive_window_estimator.hpp"

namespace imd::cli {

void add_velocity_options(CLI::App& sub, std::string& source, AdaptiveWindowParameters& estimator);

}  // namespace imd::cli
