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
  if (name == "auto") return CornerBackendKind::automatic;
  if (name == "vulkan") return CornerBackendKind::vulkan;
  if (name == "cpu") return CornerBackendKind::cpu;
  throw std::invalid_argument("corner backend '" + name + "': expected auto, vulkan or cpu");
}

BackendChoice choose_corner_backend(const std::vector<DeviceDescription>& devices) {
  for (const DeviceDescription& d : devices)
    if (d.type != "cpu") return {CornerBackendKind::vulkan, "auto: " + d.name + " is a " + d.type + " GPU"};
  if (devices.empty()) return {CornerBackendKind::cpu, "auto: no Vulkan device"};
  std::string names;
  for (const DeviceDescription& d : devices) names += (names.empty() ? "" : ", ") + d.name;
  return {CornerBackendKind::cpu, "auto: no GPU, only the CPU Vulkan device" + std::string(devices.size() > 1 ? "s " : " ") + names};
}

BackendChoice choose_corner_backend() {
  std::vector<DeviceDescription> devices;
  try {
    devices = VulkanContext::list_devices();
  } catch (const std::runtime_error&) {  // no loader or driver: no device
  }
  return choose_corner_backend(devices);
}

CornerBackend open_corner_backend(CornerBackendKind kind, SensorGeometry geometry, const HarrisParameters& parameters,
                                  std::size_t batch_size, unsigned threads) {
  std::string reason = "asked for", fallback;
  if (kind == CornerBackendKind::automatic) {
    const BackendChoice choice = choose_corner_backend();
    kind = choice.kind;
    reason = choice.reason;
  }
  if (kind == CornerBackendKind::vulkan) {
    try {
      auto vulkan = std::make_unique<VulkanBackendDetector>(geometry, parameters, batch_size);
      std::string device = vulkan->context().description().name;
      return {std::move(vulkan), "vulkan", std::move(device), 1, reason, ""};
    } catch (const std::runtime_error& e) {
      fallback = e.what();
    }
  }
  CpuDetector cpu = make_cpu_detector(geometry, parameters, threads);
  return {std::move(cpu.detector), cpu.path, "cpu", cpu.threads, fallback.empty() ? reason : "Vulkan failed: " + fallback, fallback};
}

}  // namespace imd::vk
