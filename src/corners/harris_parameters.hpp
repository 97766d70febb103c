#pragma once
// Parameters of the event-based Harris detector on local surfaces (DESIGN §2.2), and the exact
// integer arithmetic they imply.
//
// Each event's patch is binary; the Sobel kernels are integers (smoothing row C(n−1, i),
// derivative row C(n−2, i) − C(n−2, i−1), unnormalised); the Gaussian weights are fixed point
// (integers summing to about kWeightScale). With k = k_num / kKDenominator the score
//     S = kKDenominator·det M − k_num·(trace M)²,   M = Σ w·[gx², gx·gy; gx·gy, gy²]
// is an exact int64, and every backend computes the same S for the same event. In the units of
// the authors' code (kernel divided by its largest entry, weights summing to 1):
//     score = S / (kKDenominator · max_entry⁴ · kWeightScale²).

#include <cstdint>
#include <string>
#include <vector>

namespace imd {

// The corner stage's parameters (paper, Section III-A), with imd's defaults.
struct HarrisParameters {
  int radius = 5;             // l: the window is (2l+1) x (2l+1) pixels
  int window_events = 36;     // q: the newest pixels of the window that form the patch
  int sobel_size = 5;         // n: 3 or 5 (7 would overflow the exact int64 score)
  double sigma = 1.0;         // Gaussian weights over the response grid
  double k = 0.04;            // Harris k
  double threshold = 8.0;     // on the normalised score (the authors' default with their kernel)
  bool split_polarity = false;  // one surface per polarity instead of one for both

  // The paper: l = 5, q = 2l.
  static HarrisParameters paper();
  // Throws std::invalid_argument naming the first impossible parameter.
  void validate() const;
  // 2l + 1: the window's side, pixels.
  int window_side() const { return 2 * radius + 1; }
  // The side of the grid of Sobel responses inside the window.
  int response_side() const { return 2 * radius + 2 - sobel_size; }
};

inline constexpr std::int64_t kWeightScale = 1024;    // the Gaussian weights' fixed-point unit
inline constexpr std::int64_t kKDenominator = 10000;  // k is held as an integer over this

// The integer tables every backend uses, derived once from the parameters.
struct HarrisTables {
  int window_side = 0;    // as HarrisParameters::window_side()
  int response_side = 0;  // as HarrisParameters::response_side()
  int sobel_size = 0;     // n
  std::vector<std::int32_t> kernel_x;  // sobel_size², row-major: smoothing down the rows, derivative across
  std::vector<std::int32_t> kernel_y;  // its transpose
  std::vector<std::int32_t> weights;   // response_side², fixed point, sum ≈ kWeightScale
  std::int64_t k_numerator = 0;        // k = k_numerator / kKDenominator
  std::int64_t threshold = 0;          // corner iff S > threshold
  std::int32_t kernel_max = 0;         // the largest kernel entry's magnitude

  // Throws std::invalid_argument for impossible parameters.
  static HarrisTables from(const HarrisParameters& p);
};

}  // namespace imd
