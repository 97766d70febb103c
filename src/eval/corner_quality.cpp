#include "eval/corner_quality.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imd {

CornerQualityMeter::CornerQualityMeter(SensorGeometry geometry, double radius_px, int frames_per_window)
    : geometry_(geometry), radius_(radius_px), frames_per_window_(frames_per_window),
      cell_(std::max(1, static_cast<int>(std::ceil(radius_px)))) {
  if (!(radius_px > 0)) throw std::invalid_argument("corner quality: the radius must be positive");
  if (frames_per_window < 1) throw std::invalid_argument("corner quality: a window holds at least one frame");
  columns_ = static_cast<int>(geometry.width) / cell_ + 1;
  rows_ = static_cast<int>(geometry.height) / cell_ + 1;
  grid_.resize(static_cast<std::size_t>(columns_) * rows_);
}

void CornerQualityMeter::close_window(Track& t) {
  ++windows_;
  windows_detected_ += t.window_detected;
  t.window_detected = false;
}

void CornerQualityMeter::add_frame(const std::vector<TrueCorner>& truth, std::span<const CornerEvent> events) {
  for (auto& cell : grid_) cell.clear();
  const std::int64_t window = frame_ / frames_per_window_;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const TrueCorner& c = truth[i];
    if (c.id < 0) throw std::invalid_argument("corner quality: negative corner id");
    if (static_cast<std::size_t>(c.id) >= tracks_.size()) tracks_.resize(static_cast<std::size_t>(c.id) + 1);
    Track& t = tracks_[static_cast<std::size_t>(c.id)];
    if (t.window != window) {
      if (t.window >= 0) close_window(t);
      t.window = window;
    }
    ++t.visible_frames;
    const int gx = std::clamp(static_cast<int>(c.x) / cell_, 0, columns_ - 1), gy = std::clamp(static_cast<int>(c.y) / cell_, 0, rows_ - 1);
    grid_[static_cast<std::size_t>(gy) * columns_ + gx].push_back(static_cast<int>(i));
  }
  const double r2 = radius_ * radius_;
  for (const CornerEvent& e : events) {
    // The event's position is its pixel's centre.
    const double x = e.event.x + 0.5, y = e.event.y + 0.5;
    const int gx = static_cast<int>(x) / cell_, gy = static_cast<int>(y) / cell_;
    bool near = false;
    for (int cy = std::max(0, gy - 1); cy <= std::min(rows_ - 1, gy + 1); ++cy)
      for (int cx = std::max(0, gx - 1); cx <= std::min(columns_ - 1, gx + 1); ++cx)
        for (const int i : grid_[static_cast<std::size_t>(cy) * columns_ + cx]) {
          const TrueCorner& c = truth[static_cast<std::size_t>(i)];
          if ((c.x - x) * (c.x - x) + (c.y - y) * (c.y - y) > r2) continue;
          near = true;
          if (e.corner) {
            Track& t = tracks_[static_cast<std::size_t>(c.id)];
            t.detected = true;
            t.window_detected = true;
          }
        }
    ++events_;
    events_near_ += near;
    if (e.corner) {
      ++corner_events_;
      corner_events_near_ += near;
    }
  }
  ++frame_;
}

CornerQuality CornerQualityMeter::result(int min_visible_frames) const {
  CornerQuality q;
  q.events = events_;
  q.corner_events = corner_events_;
  q.events_near = events_ ? static_cast<double>(events_near_) / static_cast<double>(events_) : 0;
  q.corner_events_near = corner_events_ ? static_cast<double>(corner_events_near_) / static_cast<double>(corner_events_) : 0;
  std::uint64_t detected = 0, windows = windows_, windows_detected = windows_detected_;
  for (const Track& t : tracks_) {
    if (t.window >= 0) {  // the window still open
      ++windows;
      windows_detected += t.window_detected;
    }
    if (t.visible_frames < min_visible_frames) continue;
    ++q.tracks;
    detected += t.detected;
  }
  q.tracks_detected = q.tracks ? static_cast<double>(detected) / static_cast<double>(q.tracks) : 0;
  q.windows_detected = windows ? static_cast<double>(windows_detected) / static_cast<double>(windows) : 0;
  return q;
}

}  // namespace imd
