#pragma once
// A source of events read in pieces: every reader is one, so a recording of any size is
// processed in constant memory.

#include <cstddef>
#include <span>
#include <string>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

struct StreamInfo {
  std::string path;    // where the events come from (for messages)
  std::string format;  // format name, as `imd info` prints it
  SensorGeometry geometry;
};

class EventStream {
 public:
  virtual ~EventStream() = default;
  virtual const StreamInfo& info() const = 0;
  // Fills the front of `out` with the next events in time order and returns how many; 0 means
  // the stream has ended. Corrupt input throws FormatError; it never yields a partial event.
  virtual std::size_t read(std::span<Event> out) = 0;
  // How much of the input has been consumed, in [0, 1], for progress displays.
  virtual double fraction_done() const = 0;
};

}  // namespace imd
