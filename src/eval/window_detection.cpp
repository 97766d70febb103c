#include "eval/window_detection.hpp"

#include <algorithm>
#include <stdexcept>

namespace imd {

void PixelBox::add(int x, int y) {
  if (empty()) {
    x_min = x_max = x;
    y_min = y_max = y;
    return;
  }
  x_min = std::min(x_min, x), x_max = std::max(x_max, x);
  y_min = std::min(y_min, y), y_max = std::max(y_max, y);
}

std::int64_t PixelBox::area() const {
  return empty() ? 0 : std::int64_t{x_max - x_min + 1} * std::int64_t{y_max - y_min + 1};
}

double intersection_over_union(const PixelBox& a, const PixelBox& b) {
  if (a.empty() || b.empty()) return 0;
  const PixelBox overlap{std::max(a.x_min, b.x_min), std::max(a.y_min, b.y_min), std::min(a.x_max, b.x_max), std::min(a.y_max, b.y_max)};
  const std::int64_t both = overlap.area();
  return static_cast<double>(both) / static_cast<double>(a.area() + b.area() - both);
}

WindowDetection::WindowDetection(std::int64_t window_us) : window_us_(window_us) {
  if (window_us <= 0) throw std::invalid_argument("detection windows: the window must be positive");
}

DetectionWindow& WindowDetection::window_at(std::int64_t t) {
  if (windows_.empty()) origin_ = t - t % window_us_;
  if (t < origin_) throw std::invalid_argument("detection windows: an event before the first window");
  const auto k = static_cast<std::size_t>((t - origin_) / window_us_);
  while (windows_.size() <= k) windows_.push_back({origin_ + static_cast<std::int64_t>(windows_.size()) * window_us_, {}, {}, 0, 0});
  return windows_[k];
}

void WindowDetection::add_event(std::int64_t t, int x, int y, bool object) {
  DetectionWindow& w = window_at(t);
  if (!object) return;
  w.object.add(x, y);
  ++w.object_events;
}

void WindowDetection::add_independent(std::int64_t t, int x, int y) {
  DetectionWindow& w = window_at(t);
  w.detection.add(x, y);
  ++w.independent_events;
}

WindowDetectionSummary WindowDetection::summary() const {
  WindowDetectionSummary s;
  s.windows = windows_.size();
  double iou_sum = 0;
  for (const DetectionWindow& w : windows_) {
    if (w.object_events == 0) {
      s.false_alarm_windows += w.independent_events > 0;
      continue;
    }
    const double iou = intersection_over_union(w.object, w.detection);
    ++s.object_windows;
    iou_sum += iou;
    s.detected_windows += iou >= 0.5;
  }
  if (s.object_windows > 0) {
    s.mean_iou = iou_sum / static_cast<double>(s.object_windows);
    s.detection_rate = static_cast<double>(s.detected_windows) / static_cast<double>(s.object_windows);
  }
  return s;
}

}  // namespace imd
