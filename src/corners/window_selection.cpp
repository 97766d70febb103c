#include "corners/window_selection.hpp"

#include <algorithm>
#include <bit>
#include <functional>

namespace imd {

WindowBounds clipped_window(int x, int y, int radius, int width, int height) {
  return {std::max(0, x - radius), std::min(width - 1, x + radius), std::max(0, y - radius), std::min(height - 1, y + radius)};
}

std::uint64_t oldest_in_patch(const std::uint64_t* surface, int width, WindowBounds b, std::uint64_t now,
                              std::uint32_t q, std::vector<std::uint64_t>& scratch) {
  // Ages (now − sequence number) bucketed by bit length: the q-th newest lies in the first
  // bucket where the running count reaches q, and only that bucket needs a selection.
  std::uint32_t bucket_count[65] = {};
  std::uint32_t fired = 0;
  for (int y = b.y0; y <= b.y1; ++y) {
    const std::uint64_t* row = surface + static_cast<std::size_t>(y) * width;
    for (int x = b.x0; x <= b.x1; ++x) {
      const std::uint64_t s = row[x];
      if (s == 0) continue;
      ++bucket_count[std::bit_width(now - s)];
      ++fired;
    }
  }
  if (fired <= q) return 1;
  std::uint64_t bucket = 0;
  std::uint32_t before = 0;
  while (before + bucket_count[bucket] < q) before += bucket_count[bucket++];
  scratch.clear();
  for (int y = b.y0; y <= b.y1; ++y) {
    const std::uint64_t* row = surface + static_cast<std::size_t>(y) * width;
    for (int x = b.x0; x <= b.x1; ++x)
      if (row[x] != 0 && std::bit_width(now - row[x]) == bucket) scratch.push_back(row[x]);
  }
  const std::size_t k = q - before - 1;  // the k-th newest within the bucket
  std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k), scratch.end(), std::greater<>());
  return scratch[k];
}

void patch_rows(const std::uint64_t* surface, int width, int x, int y, int radius, WindowBounds b,
                std::uint64_t oldest_kept, std::uint32_t* rows) {
  for (int r = 0; r <= 2 * radius; ++r) {
    const int row_y = y - radius + r;
    std::uint32_t bits = 0;
    if (row_y >= b.y0 && row_y <= b.y1) {
      const std::uint64_t* row = surface + static_cast<std::size_t>(row_y) * width;
      for (int c = b.x0; c <= b.x1; ++c) bits |= static_cast<std::uint32_t>(row[c] >= oldest_kept) << (c - (x - radius));
    }
    rows[r] = bits;
  }
}

}  // namespace imd
