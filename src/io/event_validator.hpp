#pragma once
// The checks every reader applies to each decoded event: inside the sensor, polarity 0/1, time
// never going back. A failure names the file and the byte or line the event came from.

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
  EventValidator(std::string path, SensorGeometry geometry);

  void check_at_byte(const Event& e, std::uint64_t offset) {
    if (!ok(e)) throw FormatError::at_byte(path_, offset, problem(e));
    last_t_ = e.t;
  }
  void check_at_line(const Event& e, std::uint64_t line) {
    if (!ok(e)) throw FormatError::at_line(path_, line, problem(e));
    last_t_ = e.t;
  }
  void check_at_index(const Event& e, std::uint64_t index) {
    if (!ok(e)) throw FormatError::at_index(path_, index, problem(e));
    last_t_ = e.t;
  }

 private:
  bool ok(const Event& e) const {
    return e.x < geometry_.width && e.y < geometry_.height && e.p <= 1 && e.t >= last_t_;
  }
  std::string problem(const Event& e) const;

  std::string path_;
  SensorGeometry geometry_;
  std::int64_t last_t_ = INT64_MIN;
};

}  // namespace imd
