#include "objects/support_grid.hpp"

#include <algorithm>
#include <cmath>

#include "events/time_arithmetic.hpp"

namespace imd {

SupportGrid::SupportGrid(SensorGeometry geometry, const ObjectParameters& parameters)
    : cell_px_(parameters.cell_px),
      columns_((static_cast<int>(geometry.width) + parameters.cell_px - 1) / parameters.cell_px),
      rows_((static_cast<int>(geometry.height) + parameters.cell_px - 1) / parameters.cell_px),
      bins_(static_cast<std::size_t>(std::max(1L, std::lround(parameters.window_s / parameters.bin_s)))),
      bin_us_(std::max<std::int64_t>(1, std::llround(parameters.bin_s * 1e6))), parameters_(parameters) {
  const std::size_t cells = static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_);
  for (std::uint32_t x = 0; x < geometry.width; ++x) cell_column_.push_back(static_cast<int>(x) / cell_px_);
  for (std::uint32_t y = 0; y < geometry.height; ++y) cell_row_.push_back(static_cast<int>(y) / cell_px_ * columns_);
  events_.assign(cells * bins_, 0);
  evidence_.assign(cells * bins_, 0);
  evidence_box_.assign(cells * bins_, {});
  cell_events_.assign(cells, 0);
  cell_evidence_.assign(cells, 0);
  integral_events_.assign(static_cast<std::size_t>(columns_ + 1) * static_cast<std::size_t>(rows_ + 1), 0);
  integral_evidence_ = integral_events_;
  active_.assign(cells, 0);
}

void SupportGrid::advance_to(std::int64_t t) {
  const std::int64_t index = floor_div(t, bin_us_);
  if (!started_) {
    started_ = true;
    bin_index_ = index;
    current_bin_ = static_cast<std::size_t>(((index % static_cast<std::int64_t>(bins_)) + static_cast<std::int64_t>(bins_)) %
                                            static_cast<std::int64_t>(bins_));
    return;
  }
  if (index <= bin_index_) return;
  const std::int64_t steps = std::min<std::int64_t>(index - bin_index_, static_cast<std::int64_t>(bins_));
  for (std::int64_t s = 0; s < steps; ++s) {
    current_bin_ = (current_bin_ + 1) % bins_;
    for (std::size_t c = 0; c < active_.size(); ++c) {
      const std::size_t i = c * bins_ + current_bin_;
      cell_events_[c] -= events_[i];
      cell_evidence_[c] -= evidence_[i];
      events_[i] = 0;
      evidence_[i] = 0;
      evidence_box_[i] = {};
    }
  }
  // The ring's position follows the index, whatever the number of steps skipped.
  current_bin_ = static_cast<std::size_t>(((index % static_cast<std::int64_t>(bins_)) + static_cast<std::int64_t>(bins_)) %
                                          static_cast<std::int64_t>(bins_));
  bin_index_ = index;
}

SupportGrid::PixelBox SupportGrid::evidence_box(int cell) const {
  PixelBox box;
  for (std::size_t b = 0; b < bins_; ++b) {
    const PixelBox& o = evidence_box_[static_cast<std::size_t>(cell) * bins_ + b];
    box.x0 = std::min(box.x0, o.x0);
    box.y0 = std::min(box.y0, o.y0);
    box.x1 = std::max(box.x1, o.x1);
    box.y1 = std::max(box.y1, o.y1);
  }
  return box;
}

void SupportGrid::refresh() {
  const std::size_t stride = static_cast<std::size_t>(columns_ + 1);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < columns_; ++c) {
      const std::size_t i = static_cast<std::size_t>(r + 1) * stride + static_cast<std::size_t>(c + 1);
      const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(c);
      integral_events_[i] = cell_events_[cell] + integral_events_[i - 1] + integral_events_[i - stride] - integral_events_[i - stride - 1];
      integral_evidence_[i] =
          cell_evidence_[cell] + integral_evidence_[i - 1] + integral_evidence_[i - stride] - integral_evidence_[i - stride - 1];
    }
  const int k = parameters_.support_radius_cells;
  const auto box_sum = [&](const std::vector<double>& integral, int r0, int c0, int r1, int c1) {
    return integral[static_cast<std::size_t>(r1) * stride + static_cast<std::size_t>(c1)] -
           integral[static_cast<std::size_t>(r0) * stride + static_cast<std::size_t>(c1)] -
           integral[static_cast<std::size_t>(r1) * stride + static_cast<std::size_t>(c0)] +
           integral[static_cast<std::size_t>(r0) * stride + static_cast<std::size_t>(c0)];
  };
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < columns_; ++c) {
      const std::size_t cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(c);
      const int r0 = std::max(0, r - k), r1 = std::min(rows_, r + k + 1), c0 = std::max(0, c - k), c1 = std::min(columns_, c + k + 1);
      const double evidence = box_sum(integral_evidence_, r0, c0, r1, c1);
      const double events = box_sum(integral_events_, r0, c0, r1, c1);
      active_[cell] = cell_evidence_[cell] >= parameters_.min_cell_evidence && cell_evidence_[cell] > 0 &&
                      evidence >= parameters_.min_support && evidence >= parameters_.min_fraction * events;
    }
}

}  // namespace imd
