#pragma once
// The checks every reader applies to each decoded event: inside the sensor, polarity 0/1, time
// never going back (or, with a reorder window, never further back than the window behind the
// latest time so far: io/reordering_stream.hpp puts those events back in order). A failure names
// the file and the byte or line the event came from.

#include <cstdint>
#include <string>

#include "events/event.hpp"
#include "events/sensor_geometry.hpp"
#include "io/format_error.hpp"

namespace imd {

class EventValidator {
 public:
  EventValidator() = default;
  // Throws FormatError naming `path` if the geometry is impossible (zero or over 65536 a side).
  // An event may lie up to `reorder_window_us` before the latest time so far; 0 is strict order.
  EventValidator(std::string path, SensorGeometry geometry, std::int64_t reorder_window_us = 0);

  void check_at_byte(const Event& e, std::uint64_t offset) {
    if (!ok(e)) throw FormatError::at_byte(path_, offset, problem(e));
    if (e.t > latest_t_) latest_t_ = e.t;
  }
  void check_at_line(const Event& e, std::uint64_t line) {
    if (!ok(e)) throw FormatError::at_line(path_, line, problem(e));
    if (e.t > latest_t_) latest_t_ = e.t;
  }
  void check_at_index(const Event& e, std::uint64_t index) {
    if (!ok(e)) throw FormatError::at_index(path_, index, problem(e));
    if (e.t > latest_t_) latest_t_ = e.t;
  }

 private:
  bool ok(const Event& e) const {
    return e.x < geometry_.width && e.y < geometry_.height && e.p <= 1 && within_window(e.t);
  }
  // The step back, computed unsigned: exact for any two int64 times with t < latest.
  bool within_window(std::int64_t t) const {
    return t >= latest_t_ || static_cast<std::uint64_t>(latest_t_) - static_cast<std::uint64_t>(t) <= window_;
  }
  std::string problem(const Event& e) const;

  std::string path_;
  SensorGeometry geometry_;
  std::uint64_t window_ = 0;  // µs an event may lie behind latest_t_
  std::int64_t latest_t_ = INT64_MIN;
};

}  // namespace imd
