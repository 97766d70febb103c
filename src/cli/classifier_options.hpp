#pragma once
// The classification options on a command line (imd run); `--preset paper` turns imd's
// additions off, except those given explicitly.

#include <CLI/CLI.hpp>

#include "classify/mahalanobis_classifier.hpp"

namespace imd::cli {

struct ClassifierArgs {
  ClassifierOptions options;
  const CLI::App* app = nullptr;
  ClassifierOptions resolved(bool paper) const;
};

void add_classifier_options(CLI::App& sub, ClassifierArgs& args);

}  // namespace imd::cli
