#pragma once
// Sensor size: travels with every event stream so that no stage hard-codes a resolution.

#include <cstdint>
#include <string>

namespace imd {

struct SensorGeometry {
  std::uint32_t width = 0;
  std::uint32_t height = 0;

  bool valid() const { return width > 0 && height > 0 && width <= 65536 && height <= 65536; }
  bool contains(std::uint32_t x, std::uint32_t y) const { return x < width && y < height; }
  std::string to_string() const { return std::to_string(width) + "x" + std::to_string(height); }
  friend bool operator==(const SensorGeometry&, const SensorGeometry&) = default;
};

}  // namespace imd
