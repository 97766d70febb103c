// The imd program users start, linked statically so that it runs from its first microsecond:
// it blocks SIGINT and SIGTERM, then executes the real program (imd-core, in libexec), which
// inherits the blocked signals, any that came meanwhile held pending. The dynamic loader maps
// imd-core's fifty libraries for some 10 to 20 ms before its main can install anything; without
// this, a signal in that time would kill it outright instead of letting it clean up and exit
// 130 or 143 (see interruption.hpp).

#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdio>
#include <cstring>

// C library calls only, no C++ library: the smaller the program, the sooner it runs.
int main(int, char** argv) {
  sigset_t interruptions;
  sigemptyset(&interruptions);
  sigaddset(&interruptions, SIGINT);
  sigaddset(&interruptions, SIGTERM);
  sigprocmask(SIG_BLOCK, &interruptions, nullptr);
  // imd-core: IMD_CORE_FROM_BINDIR (relative, set by the build) from this program's folder.
  char core[PATH_MAX + sizeof IMD_CORE_FROM_BINDIR] = IMD_CORE_FROM_BINDIR;
  char self[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    if (char* slash = std::strrchr(self, '/')) slash[1] = '\0';
    std::snprintf(core, sizeof core, "%s%s", self, IMD_CORE_FROM_BINDIR);
  }
  ::execv(core, argv);
  std::fprintf(stderr, "imd: cannot start %s: %s (it is installed with this program)\n", core, std::strerror(errno));
  return 127;
}
