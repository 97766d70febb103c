#pragma once
// A sink of events in time order. Nothing appears under the output name until commit(); a
// writer destroyed without commit() leaves no file behind.

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// A writer of one event file, under a temporary name until commit().
class EventWriter {
 public:
  virtual ~EventWriter() = default;
  // Throws FormatError if an event lies outside the geometry, goes back in time, or cannot be
  // represented in the format.
  virtual void write(EventSpan events) = 0;
  // Finishes the file and renames it into place; without it, nothing is left at the path.
  virtual void commit() = 0;
};

}  // namespace imd
