#include "eval/gnuplot_figure.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace imd {

void render_gnuplot_png(const std::string& script, const std::string& png_path) {
  const std::string partial = png_path + ".partial.png", script_path = png_path + ".partial.gp", log = png_path + ".partial.log";
  {
    std::ofstream s(script_path);
    s << "out = '" << partial << "'\n" << script;
    if (!s) throw std::runtime_error(script_path + ": cannot write the plot script");
  }
  const std::string command = "gnuplot '" + script_path + "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  std::string message;
  if (std::ifstream l(log); l) message.assign(std::istreambuf_iterator<char>(l), {});
  std::filesystem::remove(script_path);
  std::filesystem::remove(log);
  if (status != 0 || !std::filesystem::exists(partial)) {
    std::filesystem::remove(partial);
    const bool missing = WIFEXITED(status) && WEXITSTATUS(status) == 127;
    throw std::runtime_error(png_path + ": " + (missing ? "gnuplot is not installed (Debian: gnuplot-nox)" : "gnuplot failed: " + message));
  }
  std::filesystem::rename(partial, png_path);
}

}  // namespace imd
