#include "io/png_file.hpp"

#include <png.h>

#include <cstring>

#include "io/atomic_output.hpp"
#include "io/format_error.hpp"

namespace imd {

void write_png_rgb(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<std::size_t>(width) * height * 3)
    throw FormatError::in_file(path, "PNG of " + std::to_string(width) + "x" + std::to_string(height) + " needs " +
                                         std::to_string(static_cast<std::size_t>(width) * height * 3) + " bytes");
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr))
    throw FormatError::in_file(path, std::string("PNG encoding failed: ") + image.message);
  std::vector<std::byte> bytes(size);
  if (!png_image_write_to_memory(&image, bytes.data(), &size, 0, rgb.data(), 0, nullptr))
    throw FormatError::in_file(path, std::string("PNG encoding failed: ") + image.message);
  AtomicOutput out(path);
  out.write(std::span(bytes.data(), size));
  out.commit();
}

}  // namespace imd
