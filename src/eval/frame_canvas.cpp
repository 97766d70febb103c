#include "eval/frame_canvas.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace imd {

FrameCanvas::FrameCanvas(int sensor_width, int sensor_height, int scale)
    : scale_(scale), width_(sensor_width * scale), height_(sensor_height * scale) {
  if (sensor_width <= 0 || sensor_height <= 0 || scale <= 0) throw std::invalid_argument("frame canvas: empty size");
  rgb_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 3, 255);
}

void FrameCanvas::clear(Colour c) {
  for (std::size_t i = 0; i < rgb_.size(); i += 3) rgb_[i] = c.r, rgb_[i + 1] = c.g, rgb_[i + 2] = c.b;
}

void FrameCanvas::put(int ix, int iy, Colour c) {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return;
  const std::size_t p = (static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix)) * 3;
  rgb_[p] = c.r, rgb_[p + 1] = c.g, rgb_[p + 2] = c.b;
}

void FrameCanvas::pixel(int x, int y, Colour c) {
  for (int dy = 0; dy < scale_; ++dy)
    for (int dx = 0; dx < scale_; ++dx) put(x * scale_ + dx, y * scale_ + dy, c);
}

void FrameCanvas::dot(int x, int y, int radius, Colour c) {
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) pixel(x + dx, y + dy, c);
}

void FrameCanvas::line(double x0, double y0, double x1, double y1, Colour c) {
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
  for (int i = 0; i <= steps; ++i) {
    const double f = static_cast<double>(i) / steps;
    put(static_cast<int>(std::lround(x0 + f * (x1 - x0))), static_cast<int>(std::lround(y0 + f * (y1 - y0))), c);
  }
}

void FrameCanvas::arrow(double x0, double y0, double x1, double y1, Colour c) {
  // Image coordinates of the pixel centres.
  const double s = scale_;
  const double ax = (x0 + 0.5) * s, ay = (y0 + 0.5) * s, bx = (x1 + 0.5) * s, by = (y1 + 0.5) * s;
  line(ax, ay, bx, by, c);
  const double length = std::hypot(bx - ax, by - ay);
  if (length < 2) return;
  const double head = std::min(6.0, 0.4 * length), ux = (bx - ax) / length, uy = (by - ay) / length;
  for (const double side : {-1.0, 1.0})
    line(bx, by, bx - head * (ux * 0.87 - side * uy * 0.5), by - head * (uy * 0.87 + side * ux * 0.5), c);
}

void FrameCanvas::rectangle(int x0, int y0, int x1, int y1, Colour c) {
  const double l = x0 * scale_, t = y0 * scale_, r = (x1 + 1) * scale_ - 1, b = (y1 + 1) * scale_ - 1;
  line(l, t, r, t, c);
  line(r, t, r, b, c);
  line(r, b, l, b, c);
  line(l, b, l, t, c);
}

void FrameCanvas::number(int x, int y, std::uint32_t n, Colour c) {
  // Each digit's five rows, three bits each (the top bit the left column).
  static constexpr std::uint8_t kDigits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
                                                  {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  const std::string text = std::to_string(n);
  for (std::size_t k = 0; k < text.size(); ++k) {
    const auto& glyph = kDigits[text[k] - '0'];
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col)
        if (glyph[row] & (4 >> col))
          for (int dy = 0; dy < scale_; ++dy)
            for (int dx = 0; dx < scale_; ++dx)
              put((x + static_cast<int>(k) * 4 + col) * scale_ + dx, (y + row) * scale_ + dy, c);
  }
}

}  // namespace imd
