#pragma once
// imd train's own options (the model's hyper-parameter grids and the training samples' rule),
// apart from the stages' options it shares with imd run.

#include <CLI/CLI.hpp>

#include "egomotion/egomotion_model.hpp"
#include "pipeline/training_samples.hpp"

namespace imd::cli {

void add_training_options(CLI::App& sub, TrainingOptions& training, TrainingRunOptions& run);

}  // namespace imd::cli
