#pragma once
// Sensor size: travels with every event stream so that no stage hard-codes a resolution.

#include <cstdint>
#include <string>

namespace imd {

// The sensor's size in pixels; events have 0 <= x < width, 0 <= y < height.
struct SensorGeometry {
  std::uint32_t width = 0;   // pixels
  std::uint32_t height = 0;  // pixels

  // Non-zero and at most 65536 each (an event's coordinates are 16-bit).
  bool valid() const { return width > 0 && height > 0 && width <= 65536 && height <= 65536; }
  // Whether pixel (x, y) is on the sensor.
  bool contains(std::uint32_t x, std::uint32_t y) const { return x < width && y < height; }
  // "WxH", as the command line takes it.
  std::string to_string() const { return std::to_string(width) + "x" + std::to_string(height); }
  friend bool operator==(const SensorGeometry&, const SensorGeometry&) = default;  // field by field
};

}  // namespace imd
