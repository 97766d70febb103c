#pragma once
// The q-quantile of a sample (the element at rank floor(q (n − 1))), by selection, not sorting.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace imd {

template <typename T>
double quantile(std::vector<T> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return static_cast<double>(v[k]);
}

}  // namespace imd
