#include "vulkan_buffer.hpp"

#include <stdexcept>
#include <string>

namespace imd::vk {

namespace {

std::uint32_t find_memory_type(VkPhysicalDevice physical, std::uint32_t allowed, VkMemoryPropertyFlags wanted,
                               VkMemoryPropertyFlags fallback) {
  VkPhysicalDeviceMemoryProperties props;
  vkGetPhysicalDeviceMemoryProperties(physical, &props);
  for (const VkMemoryPropertyFlags flags : {wanted, fallback})
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i)
      if ((allowed & (1u << i)) && (props.memoryTypes[i].propertyFlags & flags) == flags) return i;
  throw std::runtime_error("Vulkan: no suitable memory type");
}

}  // namespace

Buffer::Buffer(const VulkanContext& context, VkDeviceSize size, VkBufferUsageFlags usage, Where where)
    : device_(context.device()), size_(size) {
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = size;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  if (vkCreateBuffer(device_, &info, nullptr, &buffer_) != VK_SUCCESS) throw std::runtime_error("Vulkan: vkCreateBuffer failed");
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device_, buffer_, &req);
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  const std::uint32_t type = where == Where::host_visible
                                 ? find_memory_type(context.physical_device(), req.memoryTypeBits, host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT, host)
                                 : find_memory_type(context.physical_device(), req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
  VkMemoryAllocateInfo alloc{};
  alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = type;
  if (vkAllocateMemory(device_, &alloc, nullptr, &memory_) != VK_SUCCESS) {
    vkDestroyBuffer(device_, buffer_, nullptr);
    throw std::runtime_error("Vulkan: cannot allocate " + std::to_string(req.size) + " bytes");
  }
  vkBindBufferMemory(device_, buffer_, memory_, 0);
  if (where == Where::host_visible && vkMapMemory(device_, memory_, 0, VK_WHOLE_SIZE, 0, &mapped_) != VK_SUCCESS) {
    vkFreeMemory(device_, memory_, nullptr);
    vkDestroyBuffer(device_, buffer_, nullptr);
    throw std::runtime_error("Vulkan: vkMapMemory failed");
  }
}

Buffer::~Buffer() {
  if (mapped_) vkUnmapMemory(device_, memory_);
  vkDestroyBuffer(device_, buffer_, nullptr);
  vkFreeMemory(device_, memory_, nullptr);
}

}  // namespace imd::vk
