#pragma once
// Each subcommand registers itself on the top-level app and runs from the callback CLI11 calls.

#include <CLI/CLI.hpp>

namespace imd::cli {

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_devices_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_corners_command(CLI::App& app);
void add_corner_quality_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_align_command(CLI::App& app);

}  // namespace imd::cli
