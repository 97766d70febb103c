#pragma once
// The Vulkan instance, the chosen physical device and a compute queue: created once per process
// and shared by every GPU stage. A discrete GPU is preferred; Mesa's lavapipe (a CPU device) is
// accepted, which is what CI runs on.

#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

namespace imd::vk {

// A Vulkan device as imd reports it.
struct DeviceDescription {
  std::string name;  // the device's name
  std::string type;  // "discrete", "integrated", "virtual", "cpu", "other"
  std::uint32_t api_version = 0;  // VK_MAKE_API_VERSION encoding
  std::string driver;             // the driver's name
};

// How a VulkanContext of imd's own picks and sets up its device.
struct ContextOptions {
  bool validation = false;  // enable VK_LAYER_KHRONOS_validation; messages are collected
  std::optional<std::uint32_t> device_index;  // force a device; else the best one
};

// A device the caller made and owns (as VkFFT takes its user's): imd's GPU stages run on its
// queue. It must have been created with shaderInt64 enabled; the caller keeps every handle alive
// until the stages that use it are destroyed, and does not use the queue from another thread
// while a stage submits to it.
struct BorrowedDevice {
  VkInstance instance = VK_NULL_HANDLE;              // the caller's instance
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;  // the device's physical device
  VkDevice device = VK_NULL_HANDLE;                  // the device (shaderInt64 enabled)
  VkQueue queue = VK_NULL_HANDLE;  // of a family with compute
  std::uint32_t queue_family = 0;  // the queue's family
};

// A Vulkan instance, device and compute queue: imd's own, or borrowed from the caller.
class VulkanContext {
 public:
  // Throws std::runtime_error with a message saying what is missing (loader, driver, device).
  explicit VulkanContext(const ContextOptions& options = {});
  // On the caller's device; destroys nothing of it. Throws std::invalid_argument for a null
  // handle or a device without shaderInt64 or a queue family without compute.
  explicit VulkanContext(const BorrowedDevice& device);
  ~VulkanContext();
  VulkanContext(const VulkanContext&) = delete;
  VulkanContext& operator=(const VulkanContext&) = delete;

  VkInstance instance() const { return instance_; }                   // the instance in use
  VkPhysicalDevice physical_device() const { return physical_; }      // the device's physical device
  VkDevice device() const { return device_; }                         // the device in use
  VkQueue queue() const { return queue_; }                            // the compute queue stages submit to
  std::uint32_t queue_family() const { return queue_family_; }        // that queue's family
  const DeviceDescription& description() const { return description_; }  // the device, as reported
  // Validation messages (warnings and errors) received so far.
  const std::vector<std::string>& validation_messages() const { return messages_; }

  // All devices the loader can see, in enumeration order; empty when there is none.
  static std::vector<DeviceDescription> list_devices();

 private:
  void release();
  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  std::uint32_t queue_family_ = 0;
  DeviceDescription description_;
  std::vector<std::string> messages_;
  bool borrowed_ = false;  // the caller's handles: nothing to destroy
};

}  // namespace imd::vk
