#pragma once
// What a simulator knows about each event and a camera does not: which surface caused it and
// how fast that surface moved across the image. Stored per event, aligned with the event order.

#include <cstdint>

namespace imd {

enum class EventLabel : std::uint8_t { background = 0, object = 1 };

struct ImageVelocity {
  float vx = 0;  // px/s
  float vy = 0;
  friend bool operator==(const ImageVelocity&, const ImageVelocity&) = default;
};
static_assert(sizeof(ImageVelocity) == 8);

// The object's bounding box in the image at time t (pixels, inclusive).
struct RegionOfInterest {
  std::int64_t t = 0;
  int x_min = 0, y_min = 0, x_max = 0, y_max = 0;
  bool contains(int x, int y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
  friend bool operator==(const RegionOfInterest&, const RegionOfInterest&) = default;
};

// A corner of the scene where it projects at some time: `id` names the same scene corner at
// every time, (x, y) in pixel coordinates (pixel (i, j) covers [i, i+1) x [j, j+1)).
struct TrueCorner {
  int id = 0;
  double x = 0, y = 0;
};

}  // namespace imd
