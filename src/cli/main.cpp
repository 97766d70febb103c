// imd: independent motion detection for event cameras on moving robots.

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/interruption.hpp"

int main(int argc, char** argv) {
  imd::cli::handle_interruptions();
  CLI::App app{"imd: finds independently moving objects in the events of a camera on a moving robot\n"
               "(Vasco et al., ICAR 2017). Run `imd SUBCOMMAND --help` for each one's options."};
  app.require_subcommand(1);
  imd::cli::add_info_command(app);
  imd::cli::add_convert_command(app);
  imd::cli::add_devices_command(app);
  imd::cli::add_simulate_command(app);
  imd::cli::add_render_command(app);
  imd::cli::add_corners_command(app);
  imd::cli::add_corner_quality_command(app);
  imd::cli::add_track_command(app);
  imd::cli::add_train_command(app);
  imd::cli::add_run_command(app);
  imd::cli::add_eval_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a "parse error" that exits 0; every other one is a usage error: status 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imd: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
