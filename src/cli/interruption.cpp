#include "cli/interruption.hpp"

#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <thread>

#include "io/temporary_files.hpp"

namespace imd::cli {

namespace {

sigset_t interruption_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

[[noreturn]] void wait_for_signals(sigset_t set) {
  int signal = 0;
  sigwait(&set, &signal);
  const int status = 128 + signal;
  // The cleanup on a thread of its own, so that this one can take a second signal meanwhile.
  std::thread([signal, status] {
    const int removed = remove_all_temporaries();
    std::fprintf(stderr, "\nimd: interrupted (%s); removed %d unfinished output%s\n", signal == SIGINT ? "SIGINT" : "SIGTERM", removed,
                 removed == 1 ? "" : "s");
    std::fflush(stderr);
    _exit(status);
  }).detach();
  sigwait(&set, &signal);
  _exit(status);
}

}  // namespace

void handle_interruptions() {
  std::signal(SIGXFSZ, SIG_IGN);  // past RLIMIT_FSIZE: a write fails with EFBIG, reported and cleaned up
  const sigset_t set = interruption_signals();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread(wait_for_signals, set).detach();
}

}  // namespace imd::cli
