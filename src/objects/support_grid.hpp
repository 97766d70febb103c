#pragma once
// Where independent-motion evidence is dense: events and evidence counted on a coarse grid of
// cells over a sliding time window (bins of a few ms), and each cell's neighbourhood sums. The
// support is what turns scattered per-event evidence (a few per cent of the background's events
// also look independent) into regions: a moving object carries evidence over all its edges.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "events/sensor_geometry.hpp"
#include "objects/object_parameters.hpp"

namespace imd {

class SupportGrid {
 public:
  SupportGrid(SensorGeometry geometry, const ObjectParameters& parameters);
  int columns() const { return columns_; }
  int rows() const { return rows_; }
  int cell_of(int x, int y) const { return cell_row_[static_cast<std::size_t>(y)] + cell_column_[static_cast<std::size_t>(x)]; }
  // Moves the window to end at t (µs, never decreasing): bins that fall out are emptied.
  void advance_to(std::int64_t t);
  // An event at (x, y) of `cell` in the current bin, with its evidence weight (0: none).
  void add(int cell, float evidence, int x, int y) {
    const std::size_t i = static_cast<std::size_t>(cell) * bins_ + current_bin_;
    events_[i] += 1;
    cell_events_[static_cast<std::size_t>(cell)] += 1;
    if (evidence <= 0) return;
    evidence_[i] += evidence;
    cell_evidence_[static_cast<std::size_t>(cell)] += evidence;
    PixelBox& b = evidence_box_[i];
    b.x0 = std::min<std::int16_t>(b.x0, static_cast<std::int16_t>(x));
    b.y0 = std::min<std::int16_t>(b.y0, static_cast<std::int16_t>(y));
    b.x1 = std::max<std::int16_t>(b.x1, static_cast<std::int16_t>(x));
    b.y1 = std::max<std::int16_t>(b.y1, static_cast<std::int16_t>(y));
  }
  // Where a cell's evidence within the window lies (pixels, inclusive; empty when x1 < x0).
  struct PixelBox {
    std::int16_t x0 = INT16_MAX, y0 = INT16_MAX, x1 = INT16_MIN, y1 = INT16_MIN;
  };
  PixelBox evidence_box(int cell) const;
  // Marks each cell whose support makes it part of a moving object (active()).
  void refresh();
  const std::vector<std::uint8_t>& active() const { return active_; }
  // The cell's own evidence over the window.
  float cell_evidence(int cell) const { return cell_evidence_[static_cast<std::size_t>(cell)]; }

 private:
  int cell_px_, columns_, rows_;
  // Per pixel column and row: its cell's column, and its cell row's first cell (no division per event).
  std::vector<int> cell_column_, cell_row_;
  std::size_t bins_;
  std::int64_t bin_us_;
  ObjectParameters parameters_;
  bool started_ = false;
  std::int64_t bin_index_ = 0;  // of the current bin, in bin_us_ since time 0
  std::size_t current_bin_ = 0;
  std::vector<float> events_, evidence_;  // [cell][bin]
  std::vector<PixelBox> evidence_box_;    // [cell][bin]
  // Over the window, kept as events come and bins empty (integers in float: exact).
  std::vector<float> cell_events_, cell_evidence_;
  std::vector<double> integral_events_, integral_evidence_;  // (rows+1) × (columns+1)
  std::vector<std::uint8_t> active_;
};

}  // namespace imd
