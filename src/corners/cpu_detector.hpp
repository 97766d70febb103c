#pragma once
// The fastest exact CPU corner detector for the parameters on this machine: the AVX-512 path
// where the CPU and the window size allow it, else the portable fast path.

#include <memory>
#include <string>

#include "corners/corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

struct CpuDetector {
  std::unique_ptr<CornerDetector> detector;
  std::string path;  // "avx-512" or "portable"
};

CpuDetector make_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters);

}  // namespace imd
