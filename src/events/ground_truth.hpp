#pragma once
// What a simulator knows about each event and a camera does not: which surface caused it and
// how fast that surface moved across the image. Stored per event, aligned with the event order.

#include <cstdint>

namespace imd {

// A simulated event's truth: from the background (ego-motion) or the moving object.
enum class EventLabel : std::uint8_t { background = 0, object = 1 };

// A simulated event's true image velocity.
struct ImageVelocity {
  float vx = 0;  // px/s, along x
  float vy = 0;  // px/s, along y
  friend bool operator==(const ImageVelocity&, const ImageVelocity&) = default;  // field by field
};
static_assert(sizeof(ImageVelocity) == 8);

// The object's bounding box in the image at time t (pixels, inclusive).
struct RegionOfInterest {
  std::int64_t t = 0;  // µs
  int x_min = 0;       // leftmost column
  int y_min = 0;       // top row
  int x_max = 0;       // rightmost column
  int y_max = 0;       // bottom row
  // Whether pixel (x, y) lies in the box.
  bool contains(int x, int y) const { return x >= x_min && x <= x_max && y >= y_min && y <= y_max; }
  friend bool operator==(const RegionOfInterest&, const RegionOfInterest&) = default;  // field by field
};

// One object's box at time t: objects.txt's line (several objects, each with its number).
struct ObjectBox {
  std::uint32_t id = 0;   // the object, 1..N (its ObjectId in object_ids.imdarr)
  RegionOfInterest box;   // its time and bounding box
  friend bool operator==(const ObjectBox&, const ObjectBox&) = default;  // field by field
};

// A corner of the scene where it projects at some time: `id` names the same scene corner at
// every time, (x, y) in pixel coordinates (pixel (i, j) covers [i, i+1) x [j, j+1)).
struct TrueCorner {
  int id = 0;    // the scene corner
  double x = 0;  // pixels
  double y = 0;  // pixels
};

}  // namespace imd
