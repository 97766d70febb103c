#include "io/text_format.hpp"

#include <algorithm>
#include <charconv>
#include <regex>

#include "io/format_error.hpp"
#include "io/quoted_input.hpp"

namespace imd {

namespace {

// A `WxH` token in a comment, e.g. "# geometry 240x180" or "(DAVIS346 346x260; ...)".
std::optional<SensorGeometry> geometry_in_comment(std::string_view comment) {
  static const std::regex size_token(R"((^|[^0-9A-Za-z])([0-9]{1,5})x([0-9]{1,5})([^0-9A-Za-z]|$))");
  std::cmatch m;
  if (!std::regex_search(comment.begin(), comment.end(), m, size_token)) return std::nullopt;
  SensorGeometry g{static_cast<std::uint32_t>(std::stoul(m[2].str())),
                   static_cast<std::uint32_t>(std::stoul(m[3].str()))};
  return g.valid() ? std::optional(g) : std::nullopt;
}

}  // namespace

TextReader::TextReader(const std::string& path, std::optional<SensorGeometry> geometry, TextTimeUnit unit,
                       std::int64_t reorder_window_us)
    : lines_(std::make_unique<LineReader>(path)), unit_(unit) {
  info_.path = path;
  info_.format = "text";
  // Pass 1 over the leading comments (and the first event line, for the time unit).
  std::optional<SensorGeometry> from_comment;
  std::string_view line;
  while (lines_->next(line)) {
    if (is_comment_or_blank(line)) {
      if (!from_comment) from_comment = geometry_in_comment(line);
      continue;
    }
    if (unit_ == TextTimeUnit::automatic) {
      std::string_view f[1];
      split_fields(line, f, 1);
      unit_ = f[0].find_first_of(".eE") != std::string_view::npos ? TextTimeUnit::seconds
                                                                : TextTimeUnit::microseconds;
    }
    break;
  }
  info_.format = unit_ == TextTimeUnit::seconds ? "text (t in s)" : "text (t in us)";
  if (geometry) {
    info_.geometry = *geometry;
  } else if (from_comment) {
    info_.geometry = *from_comment;
  } else {
    // No size given anywhere: one streaming pass for the bounding box.
    LineReader scan(path);
    SensorGeometry g{1, 1};
    while (scan.next(line)) {
      if (is_comment_or_blank(line)) continue;
      Event e;
      if (!parse_event(line, e)) throw FormatError::at_line(path, scan.line_number(), "expected `t x y p`, got " + quote_input(line));
      g.width = std::max<std::uint32_t>(g.width, e.x + 1u);
      g.height = std::max<std::uint32_t>(g.height, e.y + 1u);
    }
    info_.geometry = g;
  }
  validator_ = EventValidator(path, info_.geometry, reorder_window_us);
  lines_ = std::make_unique<LineReader>(path);
}

bool TextReader::parse_event(std::string_view line, Event& e) {
  std::string_view f[4];
  if (split_fields(line, f, 4) != 4) return false;
  std::int64_t t, x, y, p;
  const bool time_ok = unit_ == TextTimeUnit::seconds ? parse_seconds_to_us(f[0], t) : parse_int(f[0], t);
  if (!time_ok || !parse_int(f[1], x) || !parse_int(f[2], y) || !parse_int(f[3], p)) return false;
  if (x < 0 || x > 65535 || y < 0 || y > 65535 || p < 0 || p > 255) return false;
  e = make_event(t, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(p));
  return true;
}

bool TextReader::decode_more(EventBuffer& out) {
  std::string_view line;
  for (int i = 0; i < 8192; ++i) {
    if (!lines_->next(line)) return !out.empty();
    if (is_comment_or_blank(line)) continue;
    Event e;
    if (!parse_event(line, e))
      throw FormatError::at_line(lines_->path(), lines_->line_number(),
                                 "expected `t x y p` (t in " +
                                     std::string(unit_ == TextTimeUnit::seconds ? "seconds" : "integer microseconds") +
                                     "), got " + quote_input(line));
    validator_.check_at_line(e, lines_->line_number());
    out.push_back(e);
  }
  return true;
}

TextWriter::TextWriter(const std::string& path, SensorGeometry geometry)
    : out_(path), validator_(path, geometry) {
  out_.write("# t_us x y p (p: 1 = ON); geometry " + geometry.to_string() + "\n");
}

void TextWriter::write(EventSpan events) {
  text_.clear();
  const auto append = [this](std::int64_t v, char after) {
    char digits[24];
    const auto r = std::to_chars(digits, digits + sizeof digits, v);
    text_.append(digits, r.ptr);
    text_.push_back(after);
  };
  for (const Event& e : events) {
    validator_.check_at_line(e, count_ + 2);
    ++count_;
    append(e.t, ' ');
    append(e.x, ' ');
    append(e.y, ' ');
    append(e.p, '\n');
  }
  out_.write(text_);
}

void TextWriter::commit() { out_.commit(); }

}  // namespace imd
