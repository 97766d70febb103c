#pragma once
// The caller's side of the device-side interface in the tests: a command pool, one command
// buffer and a fence on a context standing in for the caller's own device.

#include <gtest/gtest.h>

#include "vulkan_context.hpp"

namespace imd::test {

class CallerSide {
 public:
  explicit CallerSide(const vk::VulkanContext& context) : context_(context) {
    VkCommandPoolCreateInfo pool{};
    pool.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool.queueFamilyIndex = context.queue_family();
    EXPECT_EQ(vkCreateCommandPool(context.device(), &pool, nullptr, &pool_), VK_SUCCESS);
    VkCommandBufferAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    alloc.commandPool = pool_;
    alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    alloc.commandBufferCount = 1;
    EXPECT_EQ(vkAllocateCommandBuffers(context.device(), &alloc, &commands_), VK_SUCCESS);
    VkFenceCreateInfo fence{};
    fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    EXPECT_EQ(vkCreateFence(context.device(), &fence, nullptr, &fence_), VK_SUCCESS);
  }
  ~CallerSide() {
    vkDestroyFence(context_.device(), fence_, nullptr);
    vkDestroyCommandPool(context_.device(), pool_, nullptr);
  }
  CallerSide(const CallerSide&) = delete;
  CallerSide& operator=(const CallerSide&) = delete;
  VkCommandBuffer begin() {
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vkBeginCommandBuffer(commands_, &begin);
    return commands_;
  }
  void submit_and_wait() {
    vkEndCommandBuffer(commands_);
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &commands_;
    EXPECT_EQ(vkQueueSubmit(context_.queue(), 1, &submit, fence_), VK_SUCCESS);
    EXPECT_EQ(vkWaitForFences(context_.device(), 1, &fence_, VK_TRUE, UINT64_MAX), VK_SUCCESS);
    EXPECT_EQ(vkResetFences(context_.device(), 1, &fence_), VK_SUCCESS);
  }

 private:
  const vk::VulkanContext& context_;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  VkFence fence_ = VK_NULL_HANDLE;
};

}  // namespace imd::test
