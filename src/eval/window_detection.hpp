#pragma once
// The field's object-level metrics (Mitrokhin et al., IROS 2018, and after): time is cut into
// windows (10 ms); in each, the object's box is the bounding box of the events the ground truth
// gives to the object, the detection the bounding box of the events labelled independent.
// The IoU of the two boxes, and a window counts as detected when it reaches 0.5. Windows with
// no object event are not scored; those of them with a detection are counted as false alarms.

#include <cstdint>
#include <vector>

namespace imd {

struct PixelBox {
  int x_min = 0, y_min = 0, x_max = -1, y_max = -1;  // inclusive; empty when max < min
  bool empty() const { return x_max < x_min || y_max < y_min; }
  void add(int x, int y);
  std::int64_t area() const;
};

double intersection_over_union(const PixelBox& a, const PixelBox& b);

struct DetectionWindow {
  std::int64_t t_start = 0;  // µs
  PixelBox object, detection;
  std::uint64_t object_events = 0, independent_events = 0;
};

struct WindowDetectionSummary {
  std::uint64_t windows = 0, object_windows = 0, detected_windows = 0, false_alarm_windows = 0;
  double mean_iou = 0;        // over the windows with an object
  double detection_rate = 0;  // detected_windows / object_windows
};

class WindowDetection {
 public:
  explicit WindowDetection(std::int64_t window_us);
  // Every event of the recording, with whether the ground truth gives it to the object; and
  // every event labelled independent. Either stream in time order, in any interleaving.
  void add_event(std::int64_t t, int x, int y, bool object);
  void add_independent(std::int64_t t, int x, int y);
  WindowDetectionSummary summary() const;
  const std::vector<DetectionWindow>& windows() const { return windows_; }

 private:
  DetectionWindow& window_at(std::int64_t t);
  std::int64_t window_us_;
  std::int64_t origin_ = 0;
  std::vector<DetectionWindow> windows_;
};

}  // namespace imd
