#pragma once
// PNG output through libpng's simplified API, written atomically.

#include <cstdint>
#include <string>
#include <vector>

namespace imd {

// `rgb`: width * height * 3 bytes, rows top to bottom.
void write_png_rgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace imd
