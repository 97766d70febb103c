#pragma once
// A source of events read in pieces: every reader is one, so a recording of any size is
// processed in constant memory.

#include <cstddef>
#include <span>
#include <string>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// What a stream is: where from, in which format, on which sensor.
struct StreamInfo {
  std::string path;    // where the events come from (for messages)
  std::string format;  // format name, as `imd info` prints it
  SensorGeometry geometry;  // the sensor's size: from the file, the caller, or the format's default
};

// A source of events in time order (every reader is one): read() fills a span at a time.
class EventStream {
 public:
  virtual ~EventStream() = default;
  // Known once the stream is open, before any read.
  virtual const StreamInfo& info() const = 0;
  // Fills the front of `out` with the next events in time order and returns how many; 0 means
  // the stream has ended. Corrupt input throws FormatError; it never yields a partial event.
  virtual std::size_t read(std::span<Event> out) = 0;
  // How much of the input has been consumed, in [0, 1], for progress displays.
  virtual double fraction_done() const = 0;
};

}  // namespace imd
