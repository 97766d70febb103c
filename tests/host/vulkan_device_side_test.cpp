// The device-side interface as a GPU event-vision system drives it: imd's corner stage on the
// caller's VkDevice and queue, reading events from the caller's buffer and leaving scores and
// corner flags in the caller's buffers, between the caller's own commands, under the validation
// layer; the scores are the CPU reference's.

#include <cstring>

#include <gtest/gtest.h>

#include "caller_side.hpp"
#include "corners/cpu_reference_detector.hpp"
#include "test_support.hpp"
#include "vulkan_buffer.hpp"
#include "vulkan_corner_detector.hpp"

namespace imd::vk {
namespace {

using test::CallerSide;

TEST(VulkanDeviceSide, ScoresEventsInTheCallersBuffersOnTheCallersDeviceAsTheCpuReference) {
  IMD_REQUIRE_VULKAN();
  ContextOptions options;
  options.validation = true;
  VulkanContext callers(options);  // the caller's instance, device and queue
  const EventBuffer events = test::simulated_events("test-hand-130", 0.08);
  ASSERT_GT(events.size(), 20000u);
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  std::vector<CornerEvent> want;
  CpuReferenceDetector(g, p).process(events, want);
  std::size_t corners = 0;
  for (const CornerEvent& c : want) corners += c.corner;
  ASSERT_GT(corners, 100u);
  {
    const VulkanContext borrowed(BorrowedDevice{callers.instance(), callers.physical_device(), callers.device(), callers.queue(),
                                                callers.queue_family()});
    constexpr std::size_t kBatch = 4000;
    const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    // The caller's buffers: all of its events (staging), the batch the stage reads, its outputs,
    // and where the caller copies each batch's outputs to.
    Buffer staging(callers, events.size() * sizeof(Event), usage, Buffer::Where::host_visible);
    std::memcpy(staging.mapped(), events.data(), events.size() * sizeof(Event));
    Buffer batch(callers, kBatch * sizeof(Event), usage, Buffer::Where::device_local);
    Buffer scores(callers, kBatch * 8, usage, Buffer::Where::device_local), flags(callers, kBatch * 4, usage, Buffer::Where::device_local);
    Buffer all_scores(callers, events.size() * 8, usage, Buffer::Where::host_visible);
    Buffer all_flags(callers, events.size() * 4, usage, Buffer::Where::host_visible);
    VulkanCornerDetector detector(borrowed, g, p, CallerBuffers{batch.handle(), scores.handle(), flags.handle()}, {.batch_size = kBatch});
    EXPECT_THROW(detector.process(events, want), std::logic_error);
    EXPECT_THROW(detector.record(VK_NULL_HANDLE, kBatch + 1), std::invalid_argument);
    CallerSide caller(callers);
    const test::CallerBatchBuffers buffers{staging.handle(), batch.handle(), scores.handle(), flags.handle(), all_scores.handle(), all_flags.handle()};
    // Several batches in one command buffer, of uneven sizes, each between the caller's copy in
    // and copies out: the recorded barriers order them.
    std::size_t done = 0;
    while (done < events.size()) {
      VkCommandBuffer commands = caller.begin();
      for (int k = 0; k < 3 && done < events.size(); ++k) {
        const std::size_t n = std::min<std::size_t>(done % 7 == 0 ? kBatch : 2777, events.size() - done);
        test::record_batch(commands, detector, buffers, done, n);
        done += n;
      }
      caller.submit_and_wait();
    }
    const auto* got_scores = static_cast<const std::int64_t*>(all_scores.mapped());
    const auto* got_flags = static_cast<const std::uint32_t*>(all_flags.mapped());
    std::size_t differ = 0, first = events.size();
    for (std::size_t i = 0; i < events.size(); ++i)
      if ((got_scores[i] != want[i].score || got_flags[i] != (want[i].corner ? 1u : 0u)) && differ++ == 0) first = i;
    EXPECT_EQ(differ, 0u) << "first difference at event " << first;
    EXPECT_EQ(detector.events_outside_sensor(), 0u);
  }
  for (const auto& m : callers.validation_messages()) ADD_FAILURE() << "validation: " << m;
}

// An event outside the sensor cannot throw on the device: it is counted, and scored harmlessly.
TEST(VulkanDeviceSide, CountsEventsOutsideTheSensor) {
  IMD_REQUIRE_VULKAN();
  VulkanContext context;
  const SensorGeometry g{64, 48};
  EventBuffer events = test::synthetic_events(1000, g, 3);
  events[500].x = 64;
  events[600].y = 1000;
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  Buffer in(context, events.size() * sizeof(Event), usage, Buffer::Where::host_visible);
  Buffer scores(context, events.size() * 8, usage, Buffer::Where::host_visible), flags(context, events.size() * 4, usage, Buffer::Where::host_visible);
  std::memcpy(in.mapped(), events.data(), events.size() * sizeof(Event));
  VulkanCornerDetector detector(context, g, {}, CallerBuffers{in.handle(), scores.handle(), flags.handle()}, {.batch_size = 1000});
  CallerSide caller(context);
  detector.record(caller.begin(), static_cast<std::uint32_t>(events.size()));
  caller.submit_and_wait();
  EXPECT_EQ(detector.events_outside_sensor(), 2u);
  // The events before the first bad one are scored as on the CPU.
  std::vector<CornerEvent> want;
  CpuReferenceDetector(g, {}).process(EventSpan(events).first(500), want);
  const auto* got = static_cast<const std::int64_t*>(scores.mapped());
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(got[i], want[i].score) << i;
}

}  // namespace
}  // namespace imd::vk
