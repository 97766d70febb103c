#pragma once
// The corner stage's backend for a pipeline, chosen by name: auto (Vulkan on a GPU, else the
// CPU), Vulkan (on the best device the loader finds, lavapipe included) or the fastest exact CPU
// path on all cores. All give the same scores.

#include <memory>
#include <string>
#include <vector>

#include "corners/corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"
#include "parallel/worker_pool.hpp"
#include "vulkan_context.hpp"

namespace imd::vk {

// Which corner stage: auto (Vulkan on a GPU, else the CPU), Vulkan, or the CPU path.
enum class CornerBackendKind { automatic, vulkan, cpu };

CornerBackendKind parse_corner_backend(const std::string& name);  // "auto", "vulkan" or "cpu"

// What auto means on a machine with these Vulkan devices: Vulkan where one of them is a GPU (a
// device whose type is not "cpu"), the CPU path where there is none or all are CPU
// implementations such as lavapipe, which run the corner stage slower than the CPU path itself.
struct BackendChoice {
  CornerBackendKind kind;  // vulkan or cpu
  std::string reason;  // one clause, for the commands' line and JSON
};
BackendChoice choose_corner_backend(const std::vector<DeviceDescription>& devices);  // for these devices
// The same for this machine's devices (none where the loader or driver is missing).
BackendChoice choose_corner_backend();

// An opened corner stage, and what it is (for the commands' summary line and JSON).
struct CornerBackend {
  std::unique_ptr<CornerDetector> detector;  // owns its Vulkan context, if any
  std::string name;                          // "vulkan", "avx-512" or "portable"
  std::string device;                        // the Vulkan device's name, or "cpu"
  unsigned threads = 1;                      // the CPU path's threads (1 for Vulkan)
  std::string reason;                        // why this backend: asked for, or auto's reason
  std::string fallback_reason;               // why Vulkan was asked for and the CPU is used; empty otherwise
};

// With kind vulkan and no usable device, the CPU path is used and fallback_reason says why.
// `threads` is the CPU path's (>= 1).
CornerBackend open_corner_backend(CornerBackendKind kind, SensorGeometry geometry, const HarrisParameters& parameters,
                                  std::size_t batch_size = 65536, unsigned threads = all_cores());

}  // namespace imd::vk
