#include "corners/harris_parameters.hpp"

#include <cmath>
#include <stdexcept>

namespace imd {

HarrisParameters HarrisParameters::paper() {
  HarrisParameters p;
  p.radius = 5;
  p.window_events = 10;
  return p;
}

void HarrisParameters::validate() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("impossible corner parameter: " + what);
  };
  require(sobel_size == 3 || sobel_size == 5, "Sobel size must be 3 or 5 (7 would overflow the exact int64 score)");
  require(radius >= 1 && radius <= 15, "radius must be within 1..15");
  require(response_side() >= 1, "the window (2l+1) must be at least the Sobel size");
  require(window_events >= 1 && window_events <= window_side() * window_side(),
          "q must be within 1..(2l+1)^2 = " + std::to_string(window_side() * window_side()));
  require(sigma > 0, "sigma must be positive");
  require(k >= 0 && k <= 1, "k must be within [0, 1]");
  require(std::isfinite(threshold), "threshold must be a number");
}

namespace {

std::vector<std::int32_t> binomial_row(int n) {  // C(n-1, i), i = 0..n-1: Pascal's triangle
  std::vector<std::int32_t> row(static_cast<std::size_t>(n), 0);
  row[0] = 1;
  for (int i = 1; i < n; ++i)
    for (int j = i; j > 0; --j) row[static_cast<std::size_t>(j)] += row[static_cast<std::size_t>(j - 1)];
  return row;
}

}  // namespace

HarrisTables HarrisTables::from(const HarrisParameters& p) {
  p.validate();
  HarrisTables t;
  t.window_side = p.window_side();
  t.response_side = p.response_side();
  t.sobel_size = p.sobel_size;
  const int n = p.sobel_size;
  const std::vector<std::int32_t> smooth = binomial_row(n), shorter = binomial_row(n - 1);
  std::vector<std::int32_t> derivative(static_cast<std::size_t>(n), 0);  // C(n-2, i) - C(n-2, i-1)
  for (int i = 0; i < n; ++i)
    derivative[static_cast<std::size_t>(i)] = (i < n - 1 ? shorter[static_cast<std::size_t>(i)] : 0) -
                                              (i > 0 ? shorter[static_cast<std::size_t>(i - 1)] : 0);
  t.kernel_x.resize(static_cast<std::size_t>(n * n));
  t.kernel_y.resize(static_cast<std::size_t>(n * n));
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      t.kernel_x[static_cast<std::size_t>(r * n + c)] = smooth[static_cast<std::size_t>(r)] * derivative[static_cast<std::size_t>(c)];
      t.kernel_y[static_cast<std::size_t>(r * n + c)] = derivative[static_cast<std::size_t>(r)] * smooth[static_cast<std::size_t>(c)];
      t.kernel_max = std::max(t.kernel_max, std::abs(t.kernel_x[static_cast<std::size_t>(r * n + c)]));
    }
  // Gaussian weights over the response grid, normalised to sum 1, then fixed point.
  const int m = t.response_side;
  const double centre = (m - 1) / 2.0;
  std::vector<double> g(static_cast<std::size_t>(m * m));
  double sum = 0;
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      const double d2 = (r - centre) * (r - centre) + (c - centre) * (c - centre);
      sum += g[static_cast<std::size_t>(r * m + c)] = std::exp(-d2 / (2 * p.sigma * p.sigma));
    }
  t.weights.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    t.weights[i] = static_cast<std::int32_t>(std::llround(g[i] / sum * static_cast<double>(kWeightScale)));
  t.k_numerator = std::llround(p.k * static_cast<double>(kKDenominator));
  // The score must be exact in int64 for every possible patch: with G the largest |gradient|
  // (the sum of a kernel's magnitudes), each entry of M is at most W·G², so
  // kKDenominator·det M <= kKDenominator·(W·G²)² and k_num·trace² <= k_num·(2·W·G²)².
  double gradient = 0, weight_sum = 0;
  for (const auto v : t.kernel_x) gradient += std::abs(v);
  for (const auto w : t.weights) weight_sum += w;
  const double entry = weight_sum * gradient * gradient;
  const double limit = 9.2e18;
  if (static_cast<double>(kKDenominator) * entry * entry >= limit ||
      static_cast<double>(t.k_numerator) * 4 * entry * entry >= limit)
    throw std::invalid_argument("impossible corner parameter: Sobel size " + std::to_string(p.sobel_size) +
                                " makes the exact score overflow int64 (use 3 or 5)");
  const double unit = static_cast<double>(kKDenominator) * std::pow(static_cast<double>(t.kernel_max), 4) *
                      static_cast<double>(kWeightScale) * static_cast<double>(kWeightScale);
  t.threshold = static_cast<std::int64_t>(std::floor(p.threshold * unit));
  return t;
}

}  // namespace imd
