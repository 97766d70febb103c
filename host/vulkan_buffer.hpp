#pragma once
// A Vulkan buffer with its own memory: host-visible and mapped for what the host writes or
// reads every batch, device-local where the GPU alone touches it (the surface).

#include <cstddef>

#include <vulkan/vulkan.h>

#include "vulkan_context.hpp"

namespace imd::vk {

class Buffer {
 public:
  enum class Where { host_visible, device_local };
  Buffer(const VulkanContext& context, VkDeviceSize size, VkBufferUsageFlags usage, Where where);
  ~Buffer();
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  VkBuffer handle() const { return buffer_; }
  VkDeviceSize size() const { return size_; }
  // The mapped memory of a host-visible buffer (coherent: no flushes needed); null otherwise.
  void* mapped() const { return mapped_; }

 private:
  VkDevice device_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  VkDeviceMemory memory_ = VK_NULL_HANDLE;
  VkDeviceSize size_;
  void* mapped_ = nullptr;
};

}  // namespace imd::vk
