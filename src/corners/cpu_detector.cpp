#include "corners/cpu_detector.hpp"

#include <algorithm>

#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "corners/strip_threaded_detector.hpp"

namespace imd {

void CpuCornerDetector::export_columns(int first, int end, std::uint64_t* numbers) const {
  const Surface s = surface();
  const auto columns = static_cast<std::size_t>(end - first);
  for (int plane = 0; plane < s.planes; ++plane)
    for (int y = 0; y < s.height; ++y) {
      const std::uint64_t* row = s.numbers + (static_cast<std::size_t>(plane) * s.height + y) * s.width;
      std::copy(row + first, row + end, numbers);
      numbers += columns;
    }
}

std::string cpu_path(const HarrisParameters& parameters) {
  return CpuAvx512Detector::supported(parameters) ? "avx-512" : "portable";
}

std::unique_ptr<CpuCornerDetector> make_one_thread_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters) {
  if (CpuAvx512Detector::supported(parameters)) return std::make_unique<CpuAvx512Detector>(geometry, parameters);
  return std::make_unique<CpuFastDetector>(geometry, parameters);
}

CpuDetector make_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters, unsigned threads) {
  if (threads <= 1) return {make_one_thread_cpu_detector(geometry, parameters), cpu_path(parameters), 1};
  auto strips = std::make_unique<StripThreadedDetector>(geometry, parameters, threads);
  const unsigned used = strips->threads();
  return {std::move(strips), cpu_path(parameters), used};
}

}  // namespace imd
