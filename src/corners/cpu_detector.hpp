#pragma once
// The fastest exact CPU corner detector for the parameters on this machine: the AVX-512 path
// where the CPU and the window size allow it, else the portable fast path; on more than one
// thread, that path in vertical strips (strip_threaded_detector.hpp). All give the reference's
// scores.

#include <memory>
#include <string>

#include "corners/corner_detector.hpp"
#include "corners/cpu_corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// The fastest exact CPU corner stage for this machine, and what it is.
struct CpuDetector {
  std::unique_ptr<CornerDetector> detector;  // one path, or strips of it on several threads
  std::string path;      // "avx-512" or "portable"
  unsigned threads = 1;  // as many as were asked for, at most one per sensor column
};

// "avx-512" or "portable": the one-thread path these parameters run on this CPU.
std::string cpu_path(const HarrisParameters& parameters);
// That path on one thread.
std::unique_ptr<CpuCornerDetector> make_one_thread_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters);
// On `threads` threads (>= 1).
CpuDetector make_cpu_detector(SensorGeometry geometry, const HarrisParameters& parameters, unsigned threads = 1);

}  // namespace imd
