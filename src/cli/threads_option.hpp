#pragma once
// --threads for the commands whose corner stage runs on the CPU: all cores unless told.

#include <CLI/CLI.hpp>

#include "parallel/worker_pool.hpp"

namespace imd::cli {

inline void add_threads_option(CLI::App& sub, unsigned& threads) {
  threads = all_cores();
  sub.add_option("--threads", threads, "threads of the CPU corner stage (the same scores on any number); default: all cores")
      ->check(CLI::Range(1u, 1024u));
}

}  // namespace imd::cli
