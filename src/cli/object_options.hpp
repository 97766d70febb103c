#pragma once
// The object stage's parameters on a command line (imd run). `--objects auto` runs the stage
// except with `--preset paper`, whose method labels corner events only.

#include <string>

#include <CLI/CLI.hpp>

#include "objects/object_parameters.hpp"

namespace imd::cli {

struct ObjectArgs {
  std::string mode = "auto";  // auto, on, off
  ObjectParameters parameters;
  // Whether the stage runs; the parameters validated.
  bool enabled(bool paper) const;
};

void add_object_options(CLI::App& sub, ObjectArgs& args);

}  // namespace imd::cli
