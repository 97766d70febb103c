#pragma once
// The caller's side of the device-side interface in the tests: a command pool, one command
// buffer and a fence on a context standing in for the caller's own device, and a batch
// recorded between the caller's own copies.

#include <gtest/gtest.h>

#include "events/event.hpp"
#include "vulkan_context.hpp"
#include "vulkan_corner_detector.hpp"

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

// The caller's buffers: all of its events (staging), the batch the stage reads (input), the
// stage's outputs, and where the caller copies each batch's outputs to.
struct CallerBatchBuffers {
  VkBuffer staging, input, scores, flags, all_scores, all_flags;
};

// Records the batch of events [done, done + n): copied from staging into the input, the corner
// stage, its outputs copied out at `done`, and the caller's own barrier, since the next batch's
// copy in overwrites what this one read.
inline void record_batch(VkCommandBuffer commands, vk::VulkanCornerDetector& detector, const CallerBatchBuffers& b, std::size_t done,
                         std::size_t n) {
  const VkBufferCopy in{done * sizeof(Event), 0, n * sizeof(Event)};
  vkCmdCopyBuffer(commands, b.staging, b.input, 1, &in);
  detector.record(commands, static_cast<std::uint32_t>(n));
  const VkBufferCopy score_out{0, done * 8, n * 8}, flag_out{0, done * 4, n * 4};
  vkCmdCopyBuffer(commands, b.scores, b.all_scores, 1, &score_out);
  vkCmdCopyBuffer(commands, b.flags, b.all_flags, 1, &flag_out);
  const VkMemoryBarrier reuse{VK_STRUCTURE_TYPE_MEMORY_BARRIER, nullptr, VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT,
                              VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT};
  vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &reuse,
                       0, nullptr, 0, nullptr);
}

}  // namespace imd::test
