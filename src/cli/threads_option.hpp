#pragma once
// --threads for the commands whose corner stage runs on the CPU: all cores unless told.

#include <CLI/CLI.hpp>

#include "cli/option_values.hpp"
#include "parallel/worker_pool.hpp"

namespace imd::cli {

inline void add_threads_option(CLI::App& sub, unsigned& threads) {
  threads = all_cores();
  sub.add_option("--threads", threads, "threads of the CPU corner stage (the same scores on any number); default: all cores")
      ->check(integer_within(1, 1024));
}

}  // namespace imd::cli
