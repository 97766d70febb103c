#include "corner_backend.hpp"

#include <stdexcept>

#include "corners/cpu_detector.hpp"
#include "vulkan_context.hpp"
#include "vulkan_corner_detector.hpp"

namespace imd::vk {

namespace {

// The Vulkan detector together with the context it runs in, which must outlive it.
class VulkanBackendDetector : public CornerDetector {
 public:
  VulkanBackendDetector(SensorGeometry geometry, const HarrisParameters& parameters, std::size_t batch_size)
      : context_(std::make_unique<VulkanContext>()), detector_(*context_, geometry, parameters, {.batch_size = batch_size}) {}
  void process(EventSpan events, std::vector<CornerEvent>& out) override { detector_.process(events, out); }
  const VulkanContext& context() const { return *context_; }

 private:
  std::unique_ptr<VulkanContext> context_;
  VulkanCornerDetector detector_;
};

}  // namespace

CornerBackendKind parse_corner_backend(const std::string& name) {
  if (name == "vulkan") return CornerBackendKind::vulkan;
  if (name == "cpu") return CornerBackendKind::cpu;
  throw std::invalid_argument("corner backend '" + name + "': expected vulkan or cpu");
}

CornerBackend open_corner_backend(CornerBackendKind kind, SensorGeometry geometry, const HarrisParameters& parameters,
                                  std::size_t batch_size) {
  std::string reason;
  if (kind == CornerBackendKind::vulkan) {
    try {
      auto vulkan = std::make_unique<VulkanBackendDetector>(geometry, parameters, batch_size);
      std::string device = vulkan->context().description().name;
      return {std::move(vulkan), "vulkan", std::move(device), ""};
    } catch (const std::runtime_error& e) {
      reason = e.what();
    }
  }
  CpuDetector cpu = make_cpu_detector(geometry, parameters);
  return {std::move(cpu.detector), cpu.path, "cpu", reason};
}

}  // namespace imd::vk
