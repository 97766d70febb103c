#include "corners/cpu_reference_detector.hpp"

#include <algorithm>
#include <stdexcept>

#include "corners/harris_score.hpp"

namespace imd {

CpuReferenceDetector::CpuReferenceDetector(SensorGeometry geometry, const HarrisParameters& parameters)
    : geometry_(geometry), parameters_(parameters), tables_(HarrisTables::from(parameters)) {
  if (!geometry.valid()) throw std::invalid_argument("impossible sensor size " + geometry.to_string());
  surface_.assign(static_cast<std::size_t>(geometry.width) * geometry.height * (parameters.split_polarity ? 2 : 1), 0);
  patch_.resize(static_cast<std::size_t>(tables_.window_side * tables_.window_side));
}

void CpuReferenceDetector::process(EventSpan events, std::vector<CornerEvent>& out) {
  const int l = parameters_.radius, side = tables_.window_side;
  const auto w = static_cast<int>(geometry_.width), h = static_cast<int>(geometry_.height);
  for (const Event& e : events) {
    if (!geometry_.contains(e.x, e.y)) throw std::invalid_argument("event outside the sensor");
    const std::size_t plane = parameters_.split_polarity ? static_cast<std::size_t>(e.p) * w * h : 0;
    std::uint64_t* surface = surface_.data() + plane;
    surface[static_cast<std::size_t>(e.y) * w + e.x] = ++sequence_;
    // The window's pixels that have seen an event, newest first; the first q form the patch.
    candidates_.clear();
    for (int dy = -l; dy <= l; ++dy)
      for (int dx = -l; dx <= l; ++dx) {
        const int x = e.x + dx, y = e.y + dy;
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        const std::uint64_t s = surface[static_cast<std::size_t>(y) * w + x];
        if (s != 0) candidates_.emplace_back(s, (dy + l) * side + (dx + l));
      }
    const std::size_t q = std::min<std::size_t>(static_cast<std::size_t>(parameters_.window_events), candidates_.size());
    std::partial_sort(candidates_.begin(), candidates_.begin() + static_cast<std::ptrdiff_t>(q), candidates_.end(),
                      [](const auto& a, const auto& b) { return a.first > b.first; });
    std::fill(patch_.begin(), patch_.end(), 0);
    for (std::size_t i = 0; i < q; ++i) patch_[static_cast<std::size_t>(candidates_[i].second)] = 1;
    const std::int64_t score = harris_score(patch_.data(), tables_);
    out.push_back({e, score, score > tables_.threshold});
  }
}

}  // namespace imd
