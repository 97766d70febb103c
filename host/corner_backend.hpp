#pragma once
// The corner stage's backend for a pipeline, chosen by name: Vulkan (on the best device the
// loader finds, lavapipe included) or the fastest exact CPU path. All give the same scores.

#include <memory>
#include <string>

#include "corners/corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd::vk {

enum class CornerBackendKind { vulkan, cpu };

CornerBackendKind parse_corner_backend(const std::string& name);  // "vulkan" or "cpu"

struct CornerBackend {
  std::unique_ptr<CornerDetector> detector;  // owns its Vulkan context, if any
  std::string name;                          // "vulkan", "avx-512" or "portable"
  std::string device;                        // the Vulkan device's name, or "cpu"
  std::string fallback_reason;               // why Vulkan was asked for and the CPU is used; empty otherwise
};

// With kind vulkan and no usable device, the CPU path is used and fallback_reason says why.
CornerBackend open_corner_backend(CornerBackendKind kind, SensorGeometry geometry, const HarrisParameters& parameters,
                                  std::size_t batch_size = 65536);

}  // namespace imd::vk
