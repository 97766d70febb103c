#pragma once
// The largest sensor imd's per-pixel stages allocate for. An event file's header may declare any
// size up to 65536 x 65536 (its coordinates are 16-bit), and reading or converting such a file
// costs nothing per pixel; but the corner stage keeps a surface of 8 bytes per pixel and
// polarity, the tracker and object stages grids of their own, and a declared 65535 x 65535 would
// ask for tens of GiB before the first event. So the stages' callers refuse a sensor over
// kMaxStagePixels, naming the file that declared it, instead of dying in the allocator.

#include <cstdint>
#include <string>

#include "events/sensor_geometry.hpp"
#include "io/format_error.hpp"

namespace imd {

// 2^24 pixels (4096 x 4096, 18 times the 1280 x 720 of today's largest event sensors): the
// corner surfaces then take 256 MiB.
inline constexpr std::uint64_t kMaxStagePixels = std::uint64_t{1} << 24;

// Throws FormatError "PATH: its WxH sensor ..." when `geometry` is over kMaxStagePixels.
inline void require_stage_pixels(const std::string& path, SensorGeometry geometry) {
  const std::uint64_t pixels = std::uint64_t{geometry.width} * geometry.height;
  if (pixels > kMaxStagePixels)
    throw FormatError::in_file(path, "its " + geometry.to_string() + " sensor (" + std::to_string(pixels) +
                                         " pixels) is more than the " + std::to_string(kMaxStagePixels) +
                                         " (4096x4096) that imd's corner, tracking and object stages allocate for");
}

}  // namespace imd
