#include "corners/cpu_detector.hpp"

#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "corners/strip_threaded_detector.hpp"

namespace imd {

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
