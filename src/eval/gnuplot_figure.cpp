#include "eval/gnuplot_figure.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "io/temporary_files.hpp"

namespace imd {

namespace {

// gnuplot SCRIPT > LOG 2>&1, as a registered child (an interruption stops it); its wait status,
// or 127 << 8 where gnuplot cannot be started.
int run_gnuplot(const std::string& script_path, const std::string& log) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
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
  if (child.pid() <= 0) return 127 << 8;
  int status = 0;
  while (waitpid(child.pid(), &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

void render_gnuplot_png(const std::string& script, const std::string& png_path) {
  const std::string partial = png_path + ".partial.png", script_path = png_path + ".partial.gp", log = png_path + ".partial.log";
  // Each made (the figure only named: gnuplot makes it) as it is registered.
  const TemporaryPath registered_script([&] {
    std::ofstream s(script_path);
    s << "out = '" << partial << "'\n" << script;
    if (!s) throw std::runtime_error(script_path + ": cannot write the plot script");
    return script_path;
  });
  const TemporaryPath registered_log([&] {
    if (!std::ofstream(log)) throw std::runtime_error(log + ": cannot write gnuplot's log");
    return log;
  });
  TemporaryPath registered_png([&] { return partial; });
  const int status = run_gnuplot(script_path, log);
  std::string message;
  if (std::ifstream l(log); l) message.assign(std::istreambuf_iterator<char>(l), {});
  std::filesystem::remove(script_path);
  std::filesystem::remove(log);
  if (status != 0 || !std::filesystem::exists(partial)) {
    std::filesystem::remove(partial);
    const bool missing = WIFEXITED(status) && WEXITSTATUS(status) == 127;
    throw std::runtime_error(png_path + ": " + (missing ? "gnuplot is not installed (Debian: gnuplot-nox)" : "gnuplot failed: " + message));
  }
  registered_png.commit([&] { std::filesystem::rename(partial, png_path); });
}

}  // namespace imd
