#pragma once
// What every fuzz target shares: imd's parsers read files, so each input is written to a file
// of this process's own first, and every error a parser may throw for bad input is expected;
// anything else (a crash, a hang, a leak, undefined behaviour) is a finding.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

namespace imd::fuzz {

// A scratch folder of this process, removed at exit.
inline const std::string& scratch() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / ("imd-fuzz-" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(d);
    std::atexit([] { std::filesystem::remove_all((std::filesystem::temp_directory_path() / ("imd-fuzz-" + std::to_string(::getpid())))); });
    return d;
  }();
  return dir;
}

// Writes the input as `name` in the scratch folder and returns its path.
inline std::string as_file(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::string path = scratch() + "/" + name;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// Runs a parse; the errors bad input must produce (runtime_error, including FormatError, and
// invalid_argument) end it quietly.
inline int expect_errors(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace imd::fuzz
