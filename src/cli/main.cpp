// imd: independent motion detection for event cameras on moving robots.

#include <cstdio>
#include <exception>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/interruption.hpp"
#include "cli/option_values.hpp"
#include "io/output_folder.hpp"

int main(int argc, char** argv) {
  imd::cli::handle_interruptions();
  CLI::App app{"imd: finds independently moving objects in the events of a camera on a moving robot\n"
               "(Vasco et al., ICAR 2017). Run `imd SUBCOMMAND --help` for each one's options."};
  app.require_subcommand(1);
  // One line, like every other error: what was wrong and where to look.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("imd: usage error: ") + e.what() + " (--help lists the options)\n";
  });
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
  imd::cli::add_align_command(app);
  imd::cli::check_option_values(app);
  // CLI11 would only say that a subcommand is required.
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      std::fprintf(stderr, "imd: usage error: unknown subcommand \"%s\" (subcommands: %s)\n", argv[1], names.c_str());
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a "parse error" that exits 0; every other one is a usage error: status 2.
    const int status = app.exit(e);
    return status == 0 ? 0 : 2;
  } catch (const std::bad_alloc&) {
    // The last resort: every reader bounds what a header asks for, but a stage may still ask
    // for more memory than the machine has.
    std::fprintf(stderr, "imd: error: out of memory: the input needs more than this machine can allocate (a sensor size "
                         "or count in a file's header too large?)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "imd: error: %s\n", imd::with_final_names(e.what()).c_str());
    return 1;
  }
  return 0;
}
