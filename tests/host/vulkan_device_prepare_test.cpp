// record()'s pass over a batch, serial and parallel (VulkanCornerOptions::prepare), against the
// CPU reference: the same score and corner flag for every event, driven as a caller drives the
// device-side interface (its events copied in batch by batch, several batches per command
// buffer, outputs copied out), for batch sizes 1 to 65536 and counts that are not powers of two,
// steps from one event to the whole batch, simulated and real events, and events outside the
// sensor.

#include <algorithm>
#include <cstring>
#include <string>

#include <gtest/gtest.h>

#include "caller_side.hpp"
#include "corners/reference_comparison.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"
#include "vulkan_buffer.hpp"
#include "vulkan_corner_detector.hpp"

namespace imd::vk {
namespace {

constexpr PreparePass kPasses[] = {PreparePass::serial, PreparePass::parallel};

std::string pass_name(PreparePass pass) { return pass == PreparePass::serial ? "serial" : "parallel"; }

struct DeviceResults {
  std::vector<std::int64_t> scores;
  std::vector<std::uint32_t> corners;
  std::uint64_t outside = 0;
};

// Scores `events` through record(): each batch copied from the caller's staging buffer into the
// stage's input, recorded, and its outputs copied out, four batches per command buffer. Batches
// alternate between the batch size and two thirds of it, so most counts are not powers of two.
DeviceResults score_through_record(const VulkanContext& context, SensorGeometry g, const HarrisParameters& p, const EventBuffer& events,
                                   const VulkanCornerOptions& options) {
  const VkBufferUsageFlags usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  const std::size_t batch_size = options.batch_size;
  Buffer staging(context, events.size() * sizeof(Event), usage, Buffer::Where::host_visible);
  std::memcpy(staging.mapped(), events.data(), events.size() * sizeof(Event));
  Buffer input(context, batch_size * sizeof(Event), usage, Buffer::Where::device_local);
  Buffer scores(context, batch_size * 8, usage, Buffer::Where::device_local), flags(context, batch_size * 4, usage, Buffer::Where::device_local);
  Buffer all_scores(context, events.size() * 8, usage, Buffer::Where::host_visible);
  Buffer all_flags(context, events.size() * 4, usage, Buffer::Where::host_visible);
  VulkanCornerDetector detector(context, g, p, CallerBuffers{input.handle(), scores.handle(), flags.handle()}, options);
  EXPECT_EQ(detector.prepare_pass(), options.prepare);
  test::CallerSide caller(context);
  const test::CallerBatchBuffers buffers{staging.handle(), input.handle(), scores.handle(), flags.handle(), all_scores.handle(), all_flags.handle()};
  std::size_t done = 0, batches = 0;
  while (done < events.size()) {
    VkCommandBuffer commands = caller.begin();
    for (int k = 0; k < 4 && done < events.size(); ++k, ++batches) {
      const std::size_t size = batches % 2 == 0 ? batch_size : std::max<std::size_t>(1, batch_size - batch_size / 3);
      const std::size_t n = std::min(size, events.size() - done);
      test::record_batch(commands, detector, buffers, done, n);
      done += n;
    }
    caller.submit_and_wait();
  }
  DeviceResults results;
  const auto* s = static_cast<const std::int64_t*>(all_scores.mapped());
  const auto* f = static_cast<const std::uint32_t*>(all_flags.mapped());
  results.scores.assign(s, s + events.size());
  results.corners.assign(f, f + events.size());
  results.outside = detector.events_outside_sensor();
  return results;
}

void expect_as_reference(const DeviceResults& got, const std::vector<CornerEvent>& want, const std::string& what) {
  ASSERT_EQ(got.scores.size(), want.size()) << what;
  std::size_t differ = 0, first = want.size();
  for (std::size_t i = 0; i < want.size(); ++i)
    if ((got.scores[i] != want[i].score || got.corners[i] != (want[i].corner ? 1u : 0u)) && differ++ == 0) first = i;
  if (differ > 0)
    ADD_FAILURE() << what << ": " << differ << " events differ, the first " << first << " (score " << got.scores[first] << ", the reference's "
                  << want[first].score << ")";
}

const EventBuffer& simulated() {
  static const EventBuffer events = test::simulated_events("test-hand-130", 0.12);
  return events;
}

TEST(VulkanDevicePrepare, BothPassesMatchTheCpuReferenceOnSimulatedEventsForEveryBatchSize) {
  IMD_REQUIRE_VULKAN();
  const EventBuffer& events = simulated();
  ASSERT_GT(events.size(), 30000u);
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  const auto want = test::reference_corners(g, p, events);
  std::size_t corners = 0;
  for (const CornerEvent& c : want) corners += c.corner;
  ASSERT_GT(corners, 100u) << "the comparison covers corner decisions too";
  const EventBuffer head(events.begin(), events.begin() + 3000);
  const auto want_head = test::reference_corners(g, p, head);
  VulkanContext context;
  for (const PreparePass pass : kPasses) {
    for (const std::size_t batch : {std::size_t{1}, std::size_t{7}, std::size_t{513}})
      expect_as_reference(score_through_record(context, g, p, head, {.batch_size = batch, .prepare = pass}), want_head,
                          pass_name(pass) + " batch " + std::to_string(batch));
    for (const std::size_t batch : {std::size_t{1000}, std::size_t{65536}, std::size_t{40000}, events.size()})
      expect_as_reference(score_through_record(context, g, p, events, {.batch_size = batch, .prepare = pass}), want,
                          pass_name(pass) + " batch " + std::to_string(batch));
  }
}

TEST(VulkanDevicePrepare, BothPassesMatchTheCpuReferenceForEveryStepSize) {
  IMD_REQUIRE_VULKAN();
  const EventBuffer& events = simulated();
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  const auto want = test::reference_corners(g, p, events);
  const EventBuffer head(events.begin(), events.begin() + 3000);
  const auto want_head = test::reference_corners(g, p, head);
  VulkanContext context;
  // (batch, step): single-event steps, steps that do not divide the batch, one step per batch
  // (the longest a CPU device takes).
  for (const PreparePass pass : kPasses)
    for (const auto& [batch, step] : {std::pair<std::size_t, std::size_t>{700, 1}, {4096, 7}, {65536, 1000}, {32768, 32768}}) {
      const bool short_input = step == 1;
      expect_as_reference(score_through_record(context, g, p, short_input ? head : events, {.batch_size = batch, .step_size = step, .prepare = pass}),
                          short_input ? want_head : want,
                          pass_name(pass) + " batch " + std::to_string(batch) + " step " + std::to_string(step));
    }
}

TEST(VulkanDevicePrepare, BothPassesMatchTheCpuReferenceOnRealUzhSlices) {
  IMD_REQUIRE_VULKAN();
  IMD_REQUIRE_DATA();
  VulkanContext context;
  for (const char* slice : {"shapes_rotation", "dynamic_rotation"}) {
    auto reader = open_event_reader(test::data_file(std::string("uzh_event_camera_dataset/") + slice + "/events.txt"));
    const EventBuffer events = test::read_all(*reader);
    const SensorGeometry g = reader->info().geometry;
    for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters{.split_polarity = true}}) {
      const auto want = test::reference_corners(g, p, events);
      for (const PreparePass pass : kPasses)
        for (const std::size_t batch : {std::size_t{1000}, std::size_t{65536}})
          expect_as_reference(score_through_record(context, g, p, events, {.batch_size = batch, .prepare = pass}), want,
                              std::string(slice) + (p.split_polarity ? " split polarity " : " ") + pass_name(pass) + " batch " +
                                  std::to_string(batch));
    }
  }
}

// Events outside the sensor are counted and scored at the nearest pixel inside: the CPU
// reference on the events moved there gives every score.
TEST(VulkanDevicePrepare, BothPassesCountEventsOutsideTheSensorAndScoreThemAtTheNearestPixel) {
  IMD_REQUIRE_VULKAN();
  const SensorGeometry g{64, 48};
  EventBuffer events = test::synthetic_events(5000, g, 3);
  const std::size_t outside[] = {0, 500, 501, 1999, 2000, 4999};
  for (const std::size_t i : outside) {
    events[i].x = static_cast<std::uint16_t>(i % 2 == 0 ? 64 + i : events[i].x);
    events[i].y = static_cast<std::uint16_t>(i % 3 == 0 ? 65535 : 48 + i % 7);
  }
  EventBuffer clamped = events;
  for (Event& e : clamped) {
    e.x = static_cast<std::uint16_t>(std::min<std::uint32_t>(e.x, g.width - 1));
    e.y = static_cast<std::uint16_t>(std::min<std::uint32_t>(e.y, g.height - 1));
  }
  VulkanContext context;
  for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters{.split_polarity = true}}) {
    const auto want = test::reference_corners(g, p, clamped);
    for (const PreparePass pass : kPasses) {
      const DeviceResults got = score_through_record(context, g, p, events, {.batch_size = 2000, .prepare = pass});
      EXPECT_EQ(got.outside, std::size(outside)) << pass_name(pass);
      expect_as_reference(got, want, pass_name(pass) + (p.split_polarity ? " split polarity" : ""));
    }
  }
}

TEST(VulkanDevicePrepare, BothPassesRunCleanUnderTheValidationLayer) {
  IMD_REQUIRE_VULKAN();
  ContextOptions options;
  options.validation = true;
  VulkanContext context(options);
  const EventBuffer events(simulated().begin(), simulated().begin() + 20000);
  const SensorGeometry g{304, 240};
  const auto want = test::reference_corners(g, {}, events);
  for (const PreparePass pass : kPasses)
    expect_as_reference(score_through_record(context, g, {}, events, {.batch_size = 4096, .prepare = pass}), want, pass_name(pass));
  for (const auto& m : context.validation_messages()) ADD_FAILURE() << "validation: " << m;
}

TEST(VulkanDevicePrepare, AutomaticIsSerialOnACpuDeviceAndParallelElsewhere) {
  IMD_REQUIRE_VULKAN();
  VulkanContext context;
  const PreparePass expected = context.description().type == "cpu" ? PreparePass::serial : PreparePass::parallel;
  EXPECT_EQ(VulkanCornerDetector(context, {64, 48}, {}, {.batch_size = 100}).prepare_pass(), expected);
  for (const PreparePass pass : kPasses)
    EXPECT_EQ(VulkanCornerDetector(context, {64, 48}, {}, {.batch_size = 100, .prepare = pass}).prepare_pass(), pass);
}

}  // namespace
}  // namespace imd::vk
