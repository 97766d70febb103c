#include "io/event_files.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "io/aedat4_format.hpp"
#include "io/bag/bag_event_stream.hpp"
#include "io/binary_input.hpp"
#include "io/dat_format.hpp"
#include "io/dsec_hdf5_format.hpp"
#include "io/evt2_format.hpp"
#include "io/evt3_format.hpp"
#include "io/format_error.hpp"
#include "io/native_format.hpp"
#include "io/prophesee_header.hpp"

namespace imd {

namespace {

struct NamedFormat {
  EventFormat format;
  const char* name;
};
constexpr std::array<NamedFormat, 9> kFormats = {{{EventFormat::native, "native"},
                                                  {EventFormat::text, "text"},
                                                  {EventFormat::evt2, "evt2"},
                                                  {EventFormat::evt3, "evt3"},
                                                  {EventFormat::dat, "dat"},
                                                  {EventFormat::aedat4, "aedat4"},
                                                  {EventFormat::hdf5, "hdf5"},
                                                  {EventFormat::yarp, "yarp"},
                                                  {EventFormat::bag, "bag"}}};

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

std::string format_name(EventFormat f) {
  for (const auto& n : kFormats)
    if (n.format == f) return n.name;
  return "unknown";
}

EventFormat parse_format_name(const std::string& name) {
  for (const auto& n : kFormats)
    if (name == n.name) return n.format;
  throw std::invalid_argument("unknown event format \"" + name + "\" (expected one of " + format_names_help() + ")");
}

const char* format_names_help() { return "native, text, evt2, evt3, dat, aedat4, hdf5, yarp, bag"; }

EventFormat detect_format(const std::string& path) {
  if (detect_bag_format(path)) return EventFormat::bag;  // before opening: a ROS 2 bag is a folder
  BinaryInput input(path);
  std::array<std::byte, 16> head{};
  const std::size_t n = input.read_some(head);
  const auto starts = [&](const char* magic, std::size_t len) { return n >= len && std::memcmp(head.data(), magic, len) == 0; };
  if (starts(kNativeMagic.data(), kNativeMagic.size())) return EventFormat::native;
  if (starts("#!AER-DAT4.0", 12)) return EventFormat::aedat4;
  if (starts("\x89HDF\r\n\x1a\n", 8)) return EventFormat::hdf5;
  const std::string ext = extension_of(path);
  if (n > 0 && std::to_integer<char>(head[0]) == '%') {
    input.seek(0);
    const PropheseeHeader h = read_prophesee_header(input);
    if (h.encoding == "EVT2") return EventFormat::evt2;
    if (h.encoding == "EVT3") return EventFormat::evt3;
    if (ext == ".dat" || h.encoding.empty()) return EventFormat::dat;
    throw FormatError::in_file(path, "Prophesee encoding \"" + h.encoding + "\" is not supported (EVT 2.0, EVT 3.0 and DAT are)");
  }
  if (ext == ".h5" || ext == ".hdf5") return EventFormat::hdf5;
  if (ext == ".aedat4") return EventFormat::aedat4;
  // YARP: the first line looks like `12 1505.123 AE (`.
  input.seek(0);
  std::string line;
  input.read_line(line);
  static const std::regex yarp_line(R"(^\s*[0-9]+\s+[0-9.eE+-]+\s+AE\s*\(.*)");
  if (std::regex_match(line.substr(0, 256), yarp_line)) return EventFormat::yarp;
  return EventFormat::text;
}

namespace {

std::unique_ptr<EventStream> open_format_reader(const std::string& path, const ReadOptions& o) {
  // Every format has something in a file without events (a header, a comment naming the
  // sensor), so an empty file is a mistake: a copy that failed, a recording never written.
  if (std::error_code ec; std::filesystem::is_regular_file(path, ec) && std::filesystem::file_size(path, ec) == 0 && !ec)
    throw FormatError::in_file(path, "empty file (0 bytes): not an event file in any format");
  const EventFormat f = o.format ? *o.format : detect_format(path);
  if (f != EventFormat::bag) require_regular_file(path);  // a forced --format skips detection's check
  const std::int64_t w = o.reorder_window_us;
  switch (f) {
    case EventFormat::native: {
      auto r = std::make_unique<NativeReader>(path, w);
      if (o.geometry && !(*o.geometry == r->info().geometry))
        throw FormatError::in_file(path, "native files carry their geometry (" + r->info().geometry.to_string() +
                                             "); --geometry " + o.geometry->to_string() + " contradicts it");
      return r;
    }
    case EventFormat::text: return std::make_unique<TextReader>(path, o.geometry, o.text_time, w);
    case EventFormat::evt2: return std::make_unique<Evt2Reader>(path, o.geometry, w);
    case EventFormat::evt3: return std::make_unique<Evt3Reader>(path, o.geometry, w);
    case EventFormat::dat: return std::make_unique<DatReader>(path, o.geometry, w);
    case EventFormat::aedat4: return std::make_unique<Aedat4Reader>(path, o.geometry, false, w);
    case EventFormat::hdf5: return std::make_unique<DsecHdf5Reader>(path, o.geometry, w);
    case EventFormat::yarp: return std::make_unique<YarpLogReader>(path, o.geometry, o.yarp, w);
    case EventFormat::bag: return std::make_unique<BagEventStream>(path, o.events_topic, o.geometry, w);
  }
  throw std::logic_error("unhandled event format");
}

}  // namespace

std::unique_ptr<ReorderingStream> open_event_reader(const std::string& path, const ReadOptions& o) {
  if (o.reorder_window_us < 0 || o.reorder_window_us > kMaxReorderWindowUs)  // before the file is opened
    throw std::invalid_argument("reorder window " + std::to_string(o.reorder_window_us) + " us is outside 0 to " +
                                std::to_string(kMaxReorderWindowUs) + " us");
  return std::make_unique<ReorderingStream>(open_format_reader(path, o), o.reorder_window_us);
}

std::unique_ptr<EventWriter> open_event_writer(const std::string& path, SensorGeometry geometry,
                                               std::optional<EventFormat> format) {
  if (!format) {
    const std::string ext = extension_of(path);
    format = ext == ".txt" || ext == ".csv" ? EventFormat::text : ext == ".raw" ? EventFormat::evt2 : EventFormat::native;
  }
  switch (*format) {
    case EventFormat::native: return std::make_unique<NativeWriter>(path, geometry);
    case EventFormat::text: return std::make_unique<TextWriter>(path, geometry);
    case EventFormat::evt2: return std::make_unique<Evt2Writer>(path, geometry);
    case EventFormat::evt3: return std::make_unique<Evt3Writer>(path, geometry);
    default:
      throw std::invalid_argument("cannot write " + format_name(*format) + " (writable formats: native, text, evt2, evt3)");
  }
}

TextTimeUnit parse_text_time_unit(const std::string& name) {
  if (name == "auto") return TextTimeUnit::automatic;
  if (name == "us") return TextTimeUnit::microseconds;
  if (name == "s") return TextTimeUnit::seconds;
  throw std::invalid_argument("text time unit \"" + name + "\": expected auto, us or s");
}

YarpLayout parse_yarp_layout(const std::string& name) {
  if (name == "2017") return YarpLayout::codec2017;
  if (name == "24bit") return YarpLayout::bits24;
  throw std::invalid_argument("YARP layout \"" + name + "\": expected 2017 or 24bit");
}

unsigned yarp_timestamp_bits(YarpLayout layout, unsigned bits) {
  return bits != 0 ? bits : layout == YarpLayout::bits24 ? 30 : 24;
}

SensorGeometry parse_geometry(const std::string& text) {
  static const std::regex form(R"(([0-9]{1,5})[xX]([0-9]{1,5}))");
  std::smatch m;
  if (!std::regex_match(text, m, form)) throw std::invalid_argument("geometry \"" + text + "\" is not WIDTHxHEIGHT");
  const SensorGeometry g{static_cast<std::uint32_t>(std::stoul(m[1])), static_cast<std::uint32_t>(std::stoul(m[2]))};
  if (!g.valid()) throw std::invalid_argument("geometry \"" + text + "\" is outside 1..65536 per side");
  return g;
}

}  // namespace imd
