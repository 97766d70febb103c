#include "io/line_reader.hpp"

#include <charconv>
#include <cstring>
#include <limits>

#include "io/format_error.hpp"

namespace imd {

LineReader::LineReader(const std::string& path) : input_(path), buffer_(1 << 20) {}

bool LineReader::next(std::string_view& line) {
  for (;;) {
    const char* start = buffer_.data() + begin_;
    const void* nl = std::memchr(start, '\n', end_ - begin_);
    if (nl || (eof_ && begin_ < end_)) {
      const char* stop = nl ? static_cast<const char*>(nl) : buffer_.data() + end_;
      std::size_t len = static_cast<std::size_t>(stop - start);
      begin_ += len + (nl ? 1 : 0);
      if (len > 0 && start[len - 1] == '\r') --len;
      line = std::string_view(start, len);
      ++line_number_;
      return true;
    }
    if (eof_) return false;
    // Move the partial line to the front and read more; grow only for absurdly long lines.
    const std::size_t keep = end_ - begin_;
    std::memmove(buffer_.data(), buffer_.data() + begin_, keep);
    begin_ = 0;
    end_ = keep;
    if (end_ == buffer_.size()) {
      if (buffer_.size() >= (64u << 20))
        throw FormatError::at_line(path(), line_number_ + 1, "line longer than 64 MiB (not a text file?)");
      buffer_.resize(buffer_.size() * 2);
    }
    const std::size_t n = input_.read_some(std::as_writable_bytes(
        std::span(buffer_.data() + end_, buffer_.size() - end_)));
    end_ += n;
    if (n == 0) eof_ = true;
  }
}

bool is_comment_or_blank(std::string_view line) {
  const auto i = line.find_first_not_of(" \t");
  return i == std::string_view::npos || line[i] == '#';
}

std::size_t split_fields(std::string_view line, std::string_view* fields, std::size_t max) {
  std::size_t count = 0, i = 0;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == ','; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    if (i == line.size()) break;
    std::size_t j = i;
    while (j < line.size() && !blank(line[j])) ++j;
    if (count == max) return max + 1;
    fields[count++] = line.substr(i, j - i);
    i = j;
  }
  return count;
}

bool parse_int(std::string_view field, std::int64_t& value) {
  const char* b = field.data();
  const char* e = b + field.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, value);
  return ec == std::errc() && p == e && b != e;
}

bool parse_double(std::string_view field, double& value) {
  const char* b = field.data();
  const char* e = b + field.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, value);
  return ec == std::errc() && p == e && b != e;
}

bool parse_seconds_to_us(std::string_view field, std::int64_t& us) {
  std::size_t i = 0;
  std::int64_t whole = 0;
  const std::size_t n = field.size();
  if (n == 0) return false;
  bool digits = false;
  for (; i < n && field[i] >= '0' && field[i] <= '9'; ++i, digits = true) {
    if (whole > (std::numeric_limits<std::int64_t>::max() / 1000000 - 9) / 10) return false;
    whole = whole * 10 + (field[i] - '0');
  }
  std::int64_t frac = 0;
  int frac_digits = 0;
  bool round_up = false;
  if (i < n && field[i] == '.') {
    for (++i; i < n && field[i] >= '0' && field[i] <= '9'; ++i, digits = true) {
      if (frac_digits < 6) {
        frac = frac * 10 + (field[i] - '0');
        ++frac_digits;
      } else if (frac_digits == 6) {
        round_up = field[i] >= '5';
        ++frac_digits;
      }
    }
  }
  if (i != n || !digits) return false;
  for (int k = std::min(frac_digits, 6); k < 6; ++k) frac *= 10;
  us = whole * 1000000 + frac + (round_up ? 1 : 0);
  return true;
}

}  // namespace imd
