#include "corners/cpu_detector.hpp"

#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_fast_detector.hpp"

namespace imd {

CpuDetector make_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters) {
  if (CpuAvx512Detector::supported(parameters)) return {std::make_unique<CpuAvx512Detector>(geometry, parameters), "avx-512"};
  return {std::make_unique<CpuFastDetector>(geometry, parameters), "portable"};
}

}  // namespace imd
