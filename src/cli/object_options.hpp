#pragma once
// The object stage's parameters on a command line (imd run). `--objects auto` runs the stage
// except with `--preset paper`, whose method labels corner events only.

#include <string>

#include <CLI/CLI.hpp>

#include "objects/object_parameters.hpp"

namespace imd::cli {

struct ObjectArgs {
  std::string mode = "auto";  // auto, on, off
  ObjectParameters parameters;  // as given, for the 304-pixel-wide ATIS where not
  const CLI::App* sub = nullptr;  // where they were given, once added
  // Whether the stage runs; the parameters validated.
  bool enabled(bool paper) const;
  // Which of the pixel sizes were given (ObjectParameters::scaled_to keeps those).
  ObjectPixelSizesGiven pixel_sizes_given() const;
  // The parameters for a sensor of this size (ObjectParameters::scaled_to).
  ObjectParameters for_sensor(SensorGeometry geometry) const { return parameters.scaled_to(geometry, pixel_sizes_given()); }
};

void add_object_options(CLI::App& sub, ObjectArgs& args);

}  // namespace imd::cli
