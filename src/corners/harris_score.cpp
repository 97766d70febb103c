#include "corners/harris_score.hpp"

namespace imd {

std::int64_t harris_score(const std::uint8_t* patch, const HarrisTables& t) {
  const int w = t.window_side, m = t.response_side, n = t.sobel_size;
  std::int64_t xx = 0, xy = 0, yy = 0;
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      // "Valid" correlation of the patch with the two kernels at response (r, c).
      std::int64_t gx = 0, gy = 0;
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const std::int64_t v = patch[(r + a) * w + (c + b)];
          gx += v * t.kernel_x[static_cast<std::size_t>(a * n + b)];
          gy += v * t.kernel_y[static_cast<std::size_t>(a * n + b)];
        }
      const std::int64_t weight = t.weights[static_cast<std::size_t>(r * m + c)];
      xx += weight * gx * gx;
      xy += weight * gx * gy;
      yy += weight * gy * gy;
    }
  const std::int64_t det = xx * yy - xy * xy, trace = xx + yy;
  return kKDenominator * det - t.k_numerator * trace * trace;
}

}  // namespace imd
