#include "io/recording.hpp"

#include <filesystem>

#include "io/atomic_output.hpp"
#include "io/bag/bag_reader.hpp"
#include "io/event_files.hpp"
#include "io/format_error.hpp"
#include "io/pixel_budget.hpp"
#include "io/line_reader.hpp"

namespace imd {

std::string RecordingPaths::events() const {
  if (!std::filesystem::is_directory(dir) || detect_bag_format(dir)) return dir;
  for (const char* ext : {"imdev", "txt", "raw", "aedat4", "dat", "h5", "hdf5", "bag", "mcap", "db3"})
    if (std::filesystem::exists(dir + "/events." + ext)) return dir + "/events." + ext;
  return dir + "/events.imdev";
}

std::string RecordingPaths::imu() const {
  if (!std::filesystem::exists(dir + "/imu.txt") && std::filesystem::exists(dir + "/gyro.txt")) return dir + "/gyro.txt";
  return dir + "/imu.txt";
}

std::string RecordingPaths::motion_bag() const {
  if (detect_bag_format(dir)) return dir;
  if (std::filesystem::exists(joints()) || std::filesystem::exists(imu())) return {};
  const std::string e = events();
  return detect_bag_format(e) ? e : std::string();
}

std::unique_ptr<ReorderingStream> open_recording_events(const RecordingPaths& paths) {
  ReadOptions options;
  options.events_topic = paths.topics.events;
  options.reorder_window_us = paths.reorder_window_us;
  auto events = open_event_reader(paths.events(), options);
  require_stage_pixels(paths.events(), events->info().geometry);  // a recording's events go through per-pixel stages
  return events;
}

namespace {

// A line of N whitespace-separated integers into v; false if it is anything else.
template <std::size_t N>
bool parse_integers(std::string_view line, std::int64_t (&v)[N]) {
  std::string_view f[N];
  if (split_fields(line, f, N) != N) return false;
  for (std::size_t i = 0; i < N; ++i)
    if (!parse_int(f[i], v[i])) return false;
  return true;
}

}  // namespace

void write_roi_log(const std::string& path, const std::vector<RegionOfInterest>& roi) {
  std::string text = "# t_us x_min y_min x_max y_max (pixels, inclusive): the moving object's bounding box\n";
  for (const RegionOfInterest& r : roi)
    text += std::to_string(r.t) + " " + std::to_string(r.x_min) + " " + std::to_string(r.y_min) + " " +
            std::to_string(r.x_max) + " " + std::to_string(r.y_max) + "\n";
  write_file_atomically(path, text);
}

std::vector<RegionOfInterest> read_roi_log(const std::string& path) {
  LineReader lines(path);
  std::vector<RegionOfInterest> out;
  std::string_view line;
  while (lines.next(line)) {
    if (line.empty() || line[0] == '#') continue;
    std::int64_t v[5];
    if (!parse_integers(line, v))
      throw FormatError::at_line(path, lines.line_number(), "expected `t_us x_min y_min x_max y_max` (integers)");
    if (v[1] > v[3] || v[2] > v[4]) throw FormatError::at_line(path, lines.line_number(), "box with min > max");
    if (!out.empty() && v[0] < out.back().t) throw FormatError::at_line(path, lines.line_number(), "time goes back");
    out.push_back({v[0], static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3]), static_cast<int>(v[4])});
  }
  return out;
}

void write_object_boxes(const std::string& path, const std::vector<ObjectBox>& boxes) {
  std::string text = "# t_us id x_min y_min x_max y_max (pixels, inclusive): each moving object's bounding box\n";
  for (const ObjectBox& o : boxes)
    text += std::to_string(o.box.t) + " " + std::to_string(o.id) + " " + std::to_string(o.box.x_min) + " " +
            std::to_string(o.box.y_min) + " " + std::to_string(o.box.x_max) + " " + std::to_string(o.box.y_max) + "\n";
  write_file_atomically(path, text);
}

std::vector<ObjectBox> read_object_boxes(const std::string& path) {
  LineReader lines(path);
  std::vector<ObjectBox> out;
  std::string_view line;
  while (lines.next(line)) {
    if (line.empty() || line[0] == '#') continue;
    std::int64_t v[6];
    if (!parse_integers(line, v)) throw FormatError::at_line(path, lines.line_number(), "expected `t_us id x_min y_min x_max y_max` (integers)");
    if (v[1] < 1 || v[1] > 0xffffffffLL) throw FormatError::at_line(path, lines.line_number(), "object id must be 1 to 4294967295");
    if (v[2] > v[4] || v[3] > v[5]) throw FormatError::at_line(path, lines.line_number(), "box with min > max");
    if (!out.empty() && v[0] < out.back().box.t) throw FormatError::at_line(path, lines.line_number(), "time goes back");
    out.push_back({static_cast<std::uint32_t>(v[1]),
                   {v[0], static_cast<int>(v[2]), static_cast<int>(v[3]), static_cast<int>(v[4]), static_cast<int>(v[5])}});
  }
  return out;
}

}  // namespace imd
