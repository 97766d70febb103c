#pragma once
// Fast line splitting of a text file in constant memory, with line numbers for messages.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/binary_input.hpp"

namespace imd {

class LineReader {
 public:
  explicit LineReader(const std::string& path);
  // The next line without its '\n' (and without a '\r' before it); false at end of file.
  // The view stays valid until the next call.
  bool next(std::string_view& line);
  std::uint64_t line_number() const { return line_number_; }  // of the line last returned
  const std::string& path() const { return input_.path(); }
  double fraction_done() const { return input_.fraction_done(); }

 private:
  BinaryInput input_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;
  std::size_t end_ = 0;
  bool eof_ = false;
  std::uint64_t line_number_ = 0;
};

// True for lines with nothing but blanks, or whose first non-blank character is '#'.
bool is_comment_or_blank(std::string_view line);

// Splits on blanks (spaces, tabs, commas) into at most `max` fields; returns the field count, or
// max + 1 if there are more.
std::size_t split_fields(std::string_view line, std::string_view* fields, std::size_t max);

// Strict number parsing of one field: the whole field must be consumed.
bool parse_int(std::string_view field, std::int64_t& value);
bool parse_double(std::string_view field, double& value);
// Decimal seconds ("49.006624000") to integer microseconds, exactly, rounding half up below 1 µs.
bool parse_seconds_to_us(std::string_view field, std::int64_t& us);

}  // namespace imd
