#include "corners/cpu_fast_detector.hpp"

#include <algorithm>
#include <stdexcept>

#include "corners/window_selection.hpp"

namespace imd {

CpuFastDetector::CpuFastDetector(SensorGeometry geometry, const HarrisParameters& parameters)
    : geometry_(geometry), parameters_(parameters), tables_(HarrisTables::from(parameters)) {
  if (!geometry.valid()) throw std::invalid_argument("impossible sensor size " + geometry.to_string());
  if (tables_.window_side > 32) throw std::invalid_argument("the fast CPU path holds windows up to 32 pixels wide");
  surface_.assign(static_cast<std::size_t>(geometry.width) * geometry.height * (parameters.split_polarity ? 2 : 1), 0);
  const int n = tables_.sobel_size;
  // The separable factors of the reference's kernels: kernel_x = smooth (rows) x derivative (columns).
  // kernel_x[a][b] = s[a]·d[b] and kernel_y[a][b] = d[a]·s[b] with s[0] = d[0] = 1, so their
  // first rows are d and s.
  smooth_.resize(static_cast<std::size_t>(n));
  derivative_.resize(static_cast<std::size_t>(n));
  for (int b = 0; b < n; ++b) {
    derivative_[static_cast<std::size_t>(b)] = tables_.kernel_x[static_cast<std::size_t>(b)];
    smooth_[static_cast<std::size_t>(b)] = tables_.kernel_y[static_cast<std::size_t>(b)];
  }
  smooth_sum_.resize(std::size_t{1} << n);
  derivative_sum_.resize(std::size_t{1} << n);
  for (std::uint32_t m = 0; m < (1u << n); ++m)
    for (int b = 0; b < n; ++b)
      if (m & (1u << b)) {
        smooth_sum_[m] += smooth_[static_cast<std::size_t>(b)];
        derivative_sum_[m] += derivative_[static_cast<std::size_t>(b)];
      }
  values_.reserve(static_cast<std::size_t>(tables_.window_side * tables_.window_side));
}

std::int64_t CpuFastDetector::score(const std::uint32_t* rows) const {
  const int n = tables_.sobel_size, m = tables_.response_side, side = tables_.window_side;
  const std::uint32_t slice = (1u << n) - 1;
  std::int32_t s[32][32], d[32][32];  // per row and response column: smoothing and derivative sums
  for (int r = 0; r < side; ++r)
    for (int c = 0; c < m; ++c) {
      const std::uint32_t bits = (rows[r] >> c) & slice;
      s[r][c] = smooth_sum_[bits];
      d[r][c] = derivative_sum_[bits];
    }
  std::int64_t xx = 0, xy = 0, yy = 0;
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      std::int32_t gx = 0, gy = 0;
      for (int a = 0; a < n; ++a) {
        gx += smooth_[static_cast<std::size_t>(a)] * d[r + a][c];
        gy += derivative_[static_cast<std::size_t>(a)] * s[r + a][c];
      }
      const std::int64_t w = tables_.weights[static_cast<std::size_t>(r * m + c)];
      xx += w * (gx * gx);
      xy += w * (gx * gy);
      yy += w * (gy * gy);
    }
  const std::int64_t det = xx * yy - xy * xy, trace = xx + yy;
  return kKDenominator * det - tables_.k_numerator * trace * trace;
}

void CpuFastDetector::apply(const Event& e) {
  if (!geometry_.contains(e.x, e.y)) throw std::invalid_argument("event outside the sensor");
  const auto w = static_cast<std::size_t>(geometry_.width), h = static_cast<std::size_t>(geometry_.height);
  surface_[(parameters_.split_polarity ? e.p * w * h : 0) + e.y * w + e.x] = ++sequence_;
}

std::int64_t CpuFastDetector::apply_and_score(const Event& e) {
  apply(e);
  const int l = parameters_.radius;
  const auto w = static_cast<int>(geometry_.width), h = static_cast<int>(geometry_.height);
  const std::uint64_t* surface = surface_.data() + (parameters_.split_polarity ? static_cast<std::size_t>(e.p) * w * h : 0);
  std::uint32_t rows[32];
  const WindowBounds b = clipped_window(e.x, e.y, l, w, h);
  patch_rows(surface, w, e.x, e.y, l, b, oldest_in_patch(surface, w, b, sequence_, static_cast<std::uint32_t>(parameters_.window_events), values_), rows);
  return score(rows);
}

void CpuFastDetector::process(EventSpan events, std::vector<CornerEvent>& out) {
  out.reserve(out.size() + events.size());
  for (const Event& e : events) {
    const std::int64_t s = apply_and_score(e);
    out.push_back({e, s, s > tables_.threshold});
  }
}

void CpuFastDetector::score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) {
  for (std::size_t i = 0; i < events.size(); ++i)
    if (scored[i])
      *scores++ = apply_and_score(events[i]);
    else
      apply(events[i]);
}

void CpuFastDetector::import_surface(const std::uint64_t* numbers, std::uint64_t applied) {
  std::copy(numbers, numbers + surface_.size(), surface_.begin());
  sequence_ = applied;
}

CpuCornerDetector::Surface CpuFastDetector::surface() const {
  return {surface_.data(), static_cast<int>(geometry_.width), static_cast<int>(geometry_.height), parameters_.split_polarity ? 2 : 1};
}

}  // namespace imd
