#pragma once
// The one error type of every reader and writer: it names the file, where in it (byte offset or
// line number) and what was expected, so a user can find the problem without a hex editor.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace imd {

// A file that is not what it should be; the message names the file, where in it, and what was expected.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;

  // "PATH: byte N: WHAT"
  static FormatError at_byte(const std::string& path, std::uint64_t offset, const std::string& what) {
    return FormatError(path + ": byte " + std::to_string(offset) + ": " + what);
  }
  // "PATH: line N: WHAT"
  static FormatError at_line(const std::string& path, std::uint64_t line, const std::string& what) {
    return FormatError(path + ": line " + std::to_string(line) + ": " + what);
  }
  // "PATH: event N: WHAT"
  static FormatError at_index(const std::string& path, std::uint64_t index, const std::string& what) {
    return FormatError(path + ": event " + std::to_string(index) + ": " + what);
  }
  // "PATH: WHAT"
  static FormatError in_file(const std::string& path, const std::string& what) {
    return FormatError(path + ": " + what);
  }
};

}  // namespace imd
