#include "io/prophesee_header.hpp"

#include <algorithm>
#include <regex>

#include "io/format_error.hpp"
#include "io/quoted_input.hpp"

namespace imd {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::optional<SensorGeometry> geometry_of_plugin(const std::string& plugin) {
  // Sensor sizes of Prophesee's camera generations, for files that only name the plugin.
  const std::string p = lower(plugin);
  if (p.find("genx320") != std::string::npos) return SensorGeometry{320, 320};
  if (p.find("gen41") != std::string::npos || p.find("gen4") != std::string::npos ||
      p.find("imx636") != std::string::npos)
    return SensorGeometry{1280, 720};
  if (p.find("gen3") != std::string::npos) return SensorGeometry{640, 480};
  return std::nullopt;
}

}  // namespace

PropheseeHeader read_prophesee_header(BinaryInput& input) {
  PropheseeHeader h;
  std::string line;
  std::optional<std::uint32_t> width, height;
  while (input.peek() == '%') {
    const std::uint64_t at = input.offset();
    if (!input.read_line(line)) break;
    if (line.size() > 4096) throw FormatError::at_byte(input.path(), at, "header line too long (not a Prophesee file?)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string body = line.substr(1);
    const auto b = body.find_first_not_of(' ');
    body = b == std::string::npos ? "" : body.substr(b);
    if (body == "end") break;
    const auto space = body.find(' ');
    const std::string key = body.substr(0, space);
    const std::string value = space == std::string::npos ? "" : body.substr(space + 1);
    h.fields[key] = value;
    const std::string k = lower(key);
    std::smatch m;
    if (k == "evt") {
      if (value == "2.0") h.encoding = "EVT2";
      else if (value == "3.0") h.encoding = "EVT3";
      else h.encoding = "evt " + value;
    } else if (k == "format") {
      // "% format EVT3;height=720;width=1280"
      h.encoding = value.substr(0, value.find(';'));
      static const std::regex wr("width=([0-9]+)"), hr("height=([0-9]+)");
      if (std::regex_search(value, m, wr)) width = static_cast<std::uint32_t>(std::stoul(m[1]));
      if (std::regex_search(value, m, hr)) height = static_cast<std::uint32_t>(std::stoul(m[1]));
    } else if (k == "geometry") {
      static const std::regex gr("([0-9]+)x([0-9]+)");
      if (std::regex_search(value, m, gr)) {
        width = static_cast<std::uint32_t>(std::stoul(m[1]));
        height = static_cast<std::uint32_t>(std::stoul(m[2]));
      }
    } else if (k == "width" || k == "height") {
      std::uint32_t v = 0;
      try {
        v = static_cast<std::uint32_t>(std::stoul(value));
      } catch (const std::exception&) {
        throw FormatError::at_byte(input.path(), at, "header " + key + " is not a number: " + quote_input(value));
      }
      (k == "width" ? width : height) = v;
    }
  }
  if (width && height) h.geometry = SensorGeometry{*width, *height};
  else if (auto it = h.fields.find("plugin_name"); it != h.fields.end()) h.geometry = geometry_of_plugin(it->second);
  return h;
}

SensorGeometry raw_file_geometry(const PropheseeHeader& header, std::optional<SensorGeometry> override,
                                 const std::string& path) {
  if (override) return *override;
  if (header.geometry) return *header.geometry;
  throw FormatError::in_file(path, "the header gives no sensor size (no geometry, format or known plugin_name line); "
                                   "pass --geometry WxH");
}

}  // namespace imd
