#include "io/object_tracks_file.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string_view>

#include "io/format_error.hpp"
#include "io/line_reader.hpp"
#include "io/quoted_input.hpp"

namespace imd {

namespace {

constexpr std::size_t kFields = 13;
constexpr const char* kFieldNames[kFields] = {"t_us", "id", "state", "x_min", "y_min", "x_max", "y_max",
                                              "cx",   "cy", "vx",    "vy",    "events", "confidence"};

void append_float(std::string& line, float v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest form that reads back exactly
  line.append(buffer, r.ptr);
}

// Why a row cannot be written or read, or "" when it is fine (the checks both sides share).
std::string row_problem(const ObjectTrack& o) {
  if (o.id == 0) return "track id 0 (ids start at 1)";
  if (o.x_min > o.x_max || o.y_min > o.y_max) return "box with min > max";
  for (const float v : {o.cx, o.cy, o.vx, o.vy, o.confidence})
    if (!std::isfinite(v)) return "a centroid, velocity or confidence that is not finite";
  if (o.confidence < 0 || o.confidence > 1) return "confidence " + std::to_string(o.confidence) + " outside [0, 1]";
  return {};
}

// Splits on ',' exactly (an empty field is a field); returns the count, or max + 1 if more.
std::size_t split_commas(std::string_view line, std::string_view* fields, std::size_t max) {
  std::size_t n = 0;
  while (true) {
    const std::size_t comma = line.find(',');
    if (n == max) return max + 1;
    fields[n++] = line.substr(0, comma);
    if (comma == std::string_view::npos) return n;
    line.remove_prefix(comma + 1);
  }
}

bool parse_float(std::string_view field, float& value) {
  if (field.empty()) return false;
  const char* begin = field.data();
  if (*begin == '+') return false;
  const auto r = std::from_chars(begin, field.data() + field.size(), value);
  return r.ec == std::errc() && r.ptr == field.data() + field.size() && std::isfinite(value);
}

}  // namespace

const char* track_state_name(TrackState state) {
  switch (state) {
    case TrackState::tentative: return "tentative";
    case TrackState::confirmed: return "confirmed";
    case TrackState::lost: return "lost";
  }
  return "unknown";
}

bool parse_track_state(std::string_view word, TrackState& state) {
  for (const TrackState s : {TrackState::tentative, TrackState::confirmed, TrackState::lost})
    if (word == track_state_name(s)) {
      state = s;
      return true;
    }
  return false;
}

ObjectTracksWriter::ObjectTracksWriter(const std::string& path) : out_(path) {
  out_.write(std::string(kObjectTracksHeader) + "\n");
}

void ObjectTracksWriter::write(std::span<const ObjectTrack> tracks) {
  std::string text;
  text.reserve(tracks.size() * 96);
  for (const ObjectTrack& o : tracks) {
    std::string problem = row_problem(o);
    if (problem.empty() && o.t < last_t_) problem = "time goes back from " + std::to_string(last_t_) + " to " + std::to_string(o.t) + " µs";
    if (!problem.empty())
      throw std::invalid_argument(out_.path() + ": row " + std::to_string(count_ + 1) + " (track " + std::to_string(o.id) + " at " +
                                  std::to_string(o.t) + " µs): " + problem);
    last_t_ = o.t;
    ++count_;
    text += std::to_string(o.t) + ',' + std::to_string(o.id) + ',' + track_state_name(o.state) + ',' + std::to_string(o.x_min) + ',' +
            std::to_string(o.y_min) + ',' + std::to_string(o.x_max) + ',' + std::to_string(o.y_max);
    for (const float v : {o.cx, o.cy, o.vx, o.vy}) {
      text += ',';
      append_float(text, v);
    }
    text += ',' + std::to_string(o.events) + ',';
    append_float(text, o.confidence);
    text += '\n';
  }
  out_.write(text);
}

void ObjectTracksWriter::commit() { out_.commit(); }

std::vector<ObjectTrack> read_object_tracks(const std::string& path) {
  LineReader lines(path);
  std::string_view line;
  if (!lines.next(line)) throw FormatError::in_file(path, "empty: expected the header `" + std::string(kObjectTracksHeader) + "`");
  if (line != kObjectTracksHeader)
    throw FormatError::at_line(path, lines.line_number(), "expected the header `" + std::string(kObjectTracksHeader) + "`");
  std::vector<ObjectTrack> out;
  std::array<std::string_view, kFields> f;
  while (lines.next(line)) {
    if (line.empty()) continue;
    const auto fail = [&](const std::string& what) { return FormatError::at_line(path, lines.line_number(), what); };
    const std::size_t n = split_commas(line, f.data(), kFields);
    if (n != kFields)
      throw fail(n > kFields ? "more than " + std::to_string(kFields) + " fields" : std::to_string(n) + " fields, expected " + std::to_string(kFields));
    const auto integer = [&](std::size_t i, std::int64_t lo, std::int64_t hi) {
      std::int64_t v = 0;
      if (!parse_int(f[i], v) || v < lo || v > hi)
        throw fail(std::string(kFieldNames[i]) + " " + quote_input(f[i]) + " is not an integer from " + std::to_string(lo) + " to " +
                   std::to_string(hi));
      return v;
    };
    const auto real = [&](std::size_t i) {
      float v = 0;
      if (!parse_float(f[i], v)) throw fail(std::string(kFieldNames[i]) + " " + quote_input(f[i]) + " is not a finite number");
      return v;
    };
    ObjectTrack o;
    o.t = integer(0, INT64_MIN, INT64_MAX);
    o.id = static_cast<std::uint32_t>(integer(1, 1, 0xffffffffLL));
    if (!parse_track_state(f[2], o.state))
      throw fail("state " + quote_input(f[2]) + " is not tentative, confirmed or lost");
    o.x_min = static_cast<int>(integer(3, INT32_MIN, INT32_MAX));
    o.y_min = static_cast<int>(integer(4, INT32_MIN, INT32_MAX));
    o.x_max = static_cast<int>(integer(5, INT32_MIN, INT32_MAX));
    o.y_max = static_cast<int>(integer(6, INT32_MIN, INT32_MAX));
    o.cx = real(7), o.cy = real(8), o.vx = real(9), o.vy = real(10);
    o.events = static_cast<std::uint32_t>(integer(11, 0, 0xffffffffLL));
    o.confidence = real(12);
    if (const std::string problem = row_problem(o); !problem.empty()) throw fail(problem);
    if (!out.empty() && o.t < out.back().t)
      throw fail("time goes back from " + std::to_string(out.back().t) + " to " + std::to_string(o.t) + " µs");
    out.push_back(o);
  }
  return out;
}

}  // namespace imd
