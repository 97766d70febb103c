#pragma once
// Opening event files of any supported format: detection by magic bytes, then by extension,
// with an explicit override; and choosing a writer by name or extension.

#include <memory>
#include <optional>
#include <string>

#include "events/event_stream.hpp"
#include "io/event_writer.hpp"
#include "io/reordering_stream.hpp"
#include "io/text_format.hpp"
#include "io/yarp_log_format.hpp"

namespace imd {

// The formats imd reads (docs/formats.md); native, text, evt2 and evt3 it also writes.
enum class EventFormat { native, text, evt2, evt3, dat, aedat4, hdf5, yarp, bag };

std::string format_name(EventFormat f);  // "native", "text", "evt2" ..., as --from and --to take them
// Accepts the names format_name() gives; throws std::invalid_argument listing them otherwise.
EventFormat parse_format_name(const std::string& name);
const char* format_names_help();  // the names, for help texts

// A ROS bag first (a ROS 1 `.bag`, a ROS 2 folder, `.db3` or `.mcap`: io/bag/bag_reader.hpp),
// then magic bytes ("\x89IMDEVT", "#!AER-DAT4.0", HDF5's signature, a Prophesee '%' header and
// its `evt` line, a YARP `N T AE (` line), then the extension; text otherwise.
EventFormat detect_format(const std::string& path);

// How to read a file, where detection or the file itself is not enough.
struct ReadOptions {
  std::optional<EventFormat> format;          // skip detection
  std::optional<SensorGeometry> geometry;     // override what the file says (or lacks)
  TextTimeUnit text_time = TextTimeUnit::automatic;  // text: µs or seconds, or detected
  YarpOptions yarp;                                   // YARP: tick, clock width, layout, channel
  std::string events_topic;  // bag: the events' topic; empty = the bag's only topic of events
  // µs an event may lie before the latest time so far and be put back in order (counted);
  // further back is refused naming its byte or line. 0: strict time order.
  std::int64_t reorder_window_us = kDefaultReorderWindowUs;
};

// A streaming reader of the file's format, in time order within options.reorder_window_us
// (io/reordering_stream.hpp); throws FormatError naming the file when it cannot be read.
std::unique_ptr<ReorderingStream> open_event_reader(const std::string& path, const ReadOptions& options = {});

// Writable formats: native, text, evt2, evt3. Without a name: `.txt`/`.csv` text, `.raw` EVT 2.0
// (a `.raw`'s header names its encoding, so EVT 3.0 is asked for by name), anything else native.
std::unique_ptr<EventWriter> open_event_writer(const std::string& path, SensorGeometry geometry,
                                               std::optional<EventFormat> format = std::nullopt);

// The reader options by the names the command line and the Python package give them: text
// time "auto", "us" or "s"; YARP layout "2017" or "24bit"; YARP timestamp bits, 0 for the
// layout's own (24 for 2017, 30 for 24bit). Throw std::invalid_argument naming the value.
TextTimeUnit parse_text_time_unit(const std::string& name);
YarpLayout parse_yarp_layout(const std::string& name);           // "2017" or "24bit"
unsigned yarp_timestamp_bits(YarpLayout layout, unsigned bits);  // `bits`, or the layout's own for 0

// "240x180" → {240, 180}; throws std::invalid_argument on anything else.
SensorGeometry parse_geometry(const std::string& text);

}  // namespace imd
