#include "eval/gnuplot_figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/quoted_input.hpp"
#include "io/temporary_files.hpp"

namespace imd {

namespace {

// gnuplot SCRIPT, as a registered child (an interruption stops it), its stdout and stderr read
// through a pipe into `message` (not a log file: on a full disk that would be empty); its wait
// status, or 127 << 8 where gnuplot cannot be started.
int run_gnuplot(const std::string& script_path, std::string& message) {
  int pipe_ends[2];
  if (::pipe2(pipe_ends, O_CLOEXEC) != 0) throw std::runtime_error(std::string("cannot make a pipe for gnuplot: ") + std::strerror(errno));
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, pipe_ends[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&files, pipe_ends[1], STDERR_FILENO);
  // The child takes the default signal mask, not the one the interruption handler set here.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK);
  std::string program = "gnuplot", script = script_path;
  char* argv[] = {program.data(), script.data(), nullptr};
  const ChildProcess child([&] {
    pid_t pid = 0;
    return posix_spawnp(&pid, "gnuplot", &files, &attributes, argv, environ) == 0 ? pid : -1;
  });
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  ::close(pipe_ends[1]);
  char buffer[4096];
  for (ssize_t n; (n = ::read(pipe_ends[0], buffer, sizeof buffer)) != 0;) {
    if (n > 0 && message.size() < (1 << 16)) message.append(buffer, static_cast<std::size_t>(n));
    if (n < 0 && errno != EINTR) break;
  }
  ::close(pipe_ends[0]);
  if (child.pid() <= 0) return 127 << 8;
  int status = 0;
  while (waitpid(child.pid(), &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// Whether `path` ends as every complete PNG does, with its IEND chunk: gnuplot's cairo terminal
// can exit 0 with the figure cut short where a write failed (a full disk).
bool ends_like_a_png(const std::string& path) {
  static constexpr unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in || in.tellg() < static_cast<std::streamoff>(sizeof kIend)) return false;
  in.seekg(-static_cast<std::streamoff>(sizeof kIend), std::ios::end);
  char tail[sizeof kIend];
  return in.read(tail, sizeof tail) && std::memcmp(tail, kIend, sizeof kIend) == 0;
}

}  // namespace

void render_gnuplot_png(const std::string& script, const std::string& png_path) {
  const std::string partial = png_path + ".partial.png", script_path = png_path + ".partial.gp";
  // Each made (the figure only named: gnuplot makes it) as it is registered.
  const TemporaryPath registered_script([&] {
    std::ofstream s(script_path);
    s << "out = '" << partial << "'\n" << script;
    if (!s.flush()) throw std::runtime_error(script_path + ": cannot write the plot script: " + std::strerror(errno));
    return script_path;
  });
  TemporaryPath registered_png([&] { return partial; });
  std::string message;
  const int status = run_gnuplot(script_path, message);
  std::filesystem::remove(script_path);
  if (status != 0 || !std::filesystem::exists(partial) || !ends_like_a_png(partial)) {
    std::filesystem::remove(partial);
    const bool missing = WIFEXITED(status) && WEXITSTATUS(status) == 127;
    while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
    std::string what = missing ? "gnuplot is not installed (Debian: gnuplot-nox)"
                       : WIFSIGNALED(status) ? "gnuplot was killed by signal " + std::to_string(WTERMSIG(status))
                       : status != 0        ? "gnuplot failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")"
                       : std::filesystem::exists(partial) ? "gnuplot wrote an incomplete PNG (a full disk?)"
                                                          : "gnuplot wrote no PNG (a full disk?)";
    if (!missing) what += message.empty() ? "; it printed nothing" : ": " + quote_input(message, 400);
    throw std::runtime_error(png_path + ": " + what);
  }
  registered_png.commit([&] { std::filesystem::rename(partial, png_path); });
}

}  // namespace imd
