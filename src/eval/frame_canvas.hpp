#pragma once
// An RGB image of the sensor, `scale` image pixels per sensor pixel, for event frames: sensor
// pixels filled, dots and arrows drawn in sensor coordinates.

#include <cstdint>
#include <vector>

namespace imd {

struct Colour {
  std::uint8_t r, g, b;
};

class FrameCanvas {
 public:
  FrameCanvas(int sensor_width, int sensor_height, int scale);
  void clear(Colour c);
  void pixel(int x, int y, Colour c);  // one sensor pixel
  // A filled square of (2 radius + 1) sensor pixels around (x, y), clipped.
  void dot(int x, int y, int radius, Colour c);
  // From (x0, y0) to (x1, y1) in sensor coordinates (fractions allowed), with a head.
  void arrow(double x0, double y0, double x1, double y1, Colour c);
  // The outline of the box [x0, x1] × [y0, y1] in sensor pixels (inclusive), clipped.
  void rectangle(int x0, int y0, int x1, int y1, Colour c);
  // A non-negative number in 3×5-pixel digits (image pixels times the scale), its top left at
  // sensor pixel (x, y), clipped.
  void number(int x, int y, std::uint32_t n, Colour c);
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  void put(int ix, int iy, Colour c);  // one image pixel, clipped
  void line(double x0, double y0, double x1, double y1, Colour c);  // image coordinates
  int scale_, width_, height_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace imd
