// The Vulkan corner backend against the CPU reference: the same score for every event, for
// every batch size, on simulated and real events. A missing device fails (see vulkan_context_test).

#include "vulkan_corner_detector.hpp"

#include <gtest/gtest.h>

#include "corners/reference_comparison.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd::vk {
namespace {

void expect_identical(const std::vector<CornerEvent>& got, const std::vector<CornerEvent>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t differ = 0, first = got.size();
  for (std::size_t i = 0; i < got.size(); ++i)
    if (!(got[i] == want[i])) {
      if (differ++ == 0) first = i;
    }
  EXPECT_EQ(differ, 0u) << what << ": first difference at event " << first << " (score " << got[first].score << " vs "
                        << want[first].score << ")";
}

EventBuffer simulated_events() {
  static const EventBuffer events = test::simulated_events("test-hand-130", 0.12);
  return events;
}

TEST(VulkanCornerDetector, MatchesTheCpuReferenceOnSimulatedEventsForEveryBatchSize) {
  IMD_REQUIRE_VULKAN();
  const EventBuffer events = simulated_events();
  ASSERT_GT(events.size(), 30000u);
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  const auto want = test::reference_corners(g, p, events);
  std::size_t corners = 0;
  for (const auto& c : want) corners += c.corner;
  EXPECT_GT(corners, 100u) << "the comparison covers corner decisions too";
  VulkanContext context;
  const EventBuffer head(events.begin(), events.begin() + 3000);
  const auto want_head = test::reference_corners(g, p, head);
  for (const std::size_t batch : {std::size_t{1}, std::size_t{7}}) {
    VulkanCornerDetector d(context, g, p, {.batch_size = batch});
    std::vector<CornerEvent> got;
    d.process(head, got);
    expect_identical(got, want_head, "batch " + std::to_string(batch));
  }
  for (const std::size_t batch : {std::size_t{1000}, std::size_t{65536}, events.size()}) {
    VulkanCornerDetector d(context, g, p, {.batch_size = batch});
    std::vector<CornerEvent> got;
    // Fed in uneven spans: the batches, not the calls, are the transport unit.
    d.process(EventSpan(events).first(12345), got);
    d.process(EventSpan(events).subspan(12345), got);
    expect_identical(got, want, "batch " + std::to_string(batch));
  }
}

TEST(VulkanCornerDetector, MatchesTheCpuReferenceForEveryStepSize) {
  IMD_REQUIRE_VULKAN();
  const EventBuffer events = simulated_events();
  const SensorGeometry g{304, 240};
  const HarrisParameters p;
  const auto want = test::reference_corners(g, p, events);
  VulkanContext context;
  // (batch, step): single-event steps, steps that do not divide the batch, one step per batch.
  for (const auto& [batch, step] : {std::pair<std::size_t, std::size_t>{700, 1}, {4096, 7}, {65536, 1000}, {32768, 32768},
                                   {events.size(), 2048}}) {
    const EventBuffer& input = step == 1 ? EventBuffer(events.begin(), events.begin() + 3000) : events;
    const auto expected = step == 1 ? test::reference_corners(g, p, input) : want;
    VulkanCornerDetector d(context, g, p, {.batch_size = batch, .step_size = step});
    EXPECT_EQ(d.step_size(), step);
    std::vector<CornerEvent> got;
    d.process(input, got);
    expect_identical(got, expected, "batch " + std::to_string(batch) + " step " + std::to_string(step));
  }
  EXPECT_EQ(VulkanCornerDetector(context, g, p, {.batch_size = 100, .step_size = 5000}).step_size(), 100u) << "a step never exceeds its batch";
  // A CPU device's loops end after 65,535 iterations: a longer step than kLongestCpuDeviceStep is refused there.
  if (context.description().type == "cpu") {
    EXPECT_THROW(VulkanCornerDetector(context, g, p, {.batch_size = 65536, .step_size = kLongestCpuDeviceStep + 1}), std::invalid_argument);
  }
}

TEST(VulkanCornerDetector, DecidesWindowsOfSaturatedAgesExactly) {
  IMD_REQUIRE_VULKAN();
  // Ages saturate after 2^32 - 2 events; with the limit at a few hundred, many windows need the
  // order among saturated pixels, as a window left alone for hours of events would.
  const EventBuffer events = simulated_events();
  const SensorGeometry g{304, 240};
  VulkanContext context;
  for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3}}) {
    const auto want = test::reference_corners(g, p, events);
    for (const std::uint32_t limit : {300u, 5000u}) {
      VulkanCornerDetector d(context, g, p, {.batch_size = 4096, .age_limit = limit});
      std::vector<CornerEvent> got;
      d.process(events, got);
      expect_identical(got, want, "q " + std::to_string(p.window_events) + " age limit " + std::to_string(limit));
    }
  }
}

TEST(VulkanCornerDetector, MatchesTheCpuReferenceOnRealUzhSlices) {
  IMD_REQUIRE_VULKAN();
  IMD_REQUIRE_DATA();
  VulkanContext context;
  for (const char* slice : {"shapes_rotation", "poster_translation", "dynamic_rotation", "boxes_translation"}) {
    auto reader = open_event_reader(test::data_file(std::string("uzh_event_camera_dataset/") + slice + "/events.txt"));
    const EventBuffer events = test::read_all(*reader);
    const SensorGeometry g = reader->info().geometry;
    for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters::paper(), HarrisParameters{.split_polarity = true},
                                      HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3}}) {
      const auto want = test::reference_corners(g, p, events);
      for (const std::size_t batch : {std::size_t{1000}, std::size_t{65536}}) {
        VulkanCornerDetector d(context, g, p, {.batch_size = batch});
        std::vector<CornerEvent> got;
        d.process(events, got);
        expect_identical(got, want, std::string(slice) + " q " + std::to_string(p.window_events) + " batch " + std::to_string(batch));
      }
    }
  }
}

TEST(VulkanCornerDetector, RunsCleanUnderTheValidationLayer) {
  IMD_REQUIRE_VULKAN();
  ContextOptions options;
  options.validation = true;
  VulkanContext context(options);
  {
    VulkanCornerDetector d(context, {304, 240}, HarrisParameters{}, {.batch_size = 4096});
    std::vector<CornerEvent> out;
    const EventBuffer events = simulated_events();
    d.process(EventSpan(events).first(20000), out);
    EXPECT_EQ(out.size(), 20000u);
  }
  for (const auto& m : context.validation_messages()) ADD_FAILURE() << "validation: " << m;
}

TEST(VulkanCornerDetector, RejectsWhatItCannotHold) {
  IMD_REQUIRE_VULKAN();
  VulkanContext context;
  EXPECT_THROW(VulkanCornerDetector(context, {304, 240}, HarrisParameters{}, {.batch_size = 0}), std::invalid_argument);
  EXPECT_THROW(VulkanCornerDetector(context, {304, 240}, HarrisParameters{}, {.batch_size = std::size_t{65535} * 64 + 1}), std::invalid_argument);
  EXPECT_THROW(VulkanCornerDetector(context, {304, 240}, HarrisParameters{.window_events = 200}), std::invalid_argument);  // q > (2l+1)²
  EXPECT_THROW(VulkanCornerDetector(context, {304, 240}, HarrisParameters{}, {.step_size = 1}), std::invalid_argument);  // 65536 steps
  EXPECT_THROW(VulkanCornerDetector(context, {304, 240}, HarrisParameters{}, {.batch_size = 4096, .age_limit = 0}), std::invalid_argument);
}

// Prophesee's HD sensor (Gen4, IMX636, 1280x720): a surface of 0.9 M pixels, addresses past 10
// bits, on the simulated preset of that size and, with IMD_DATA_DIR, the real Gen4 recording.
TEST(VulkanCornerDetector, MatchesTheCpuReferenceAt1280x720) {
  IMD_REQUIRE_VULKAN();
  const SensorGeometry g{1280, 720};
  const HarrisParameters p;
  std::vector<std::pair<std::string, EventBuffer>> inputs;
  inputs.emplace_back("test-hd-1280, 20 ms", test::simulated_events("test-hd-1280", 0.02));
  if (!test::data_dir().empty()) {
    auto gen4 = open_event_reader(test::data_file("prophesee_raw/expelliarmus_evt3_sample.raw"));
    ASSERT_EQ(gen4->info().geometry, g);
    inputs.emplace_back("Gen4 EVT 3.0 sample", test::read_all(*gen4, 65536));
  }
  VulkanContext context;
  for (const auto& [what, events] : inputs) {
    const auto want = test::reference_corners(g, p, events);
    for (const std::size_t batch : {std::size_t{4096}, std::size_t{65536}}) {
      VulkanCornerDetector d(context, g, p, {.batch_size = batch});
      std::vector<CornerEvent> got;
      d.process(EventSpan(events).first(events.size() / 3), got);
      d.process(EventSpan(events).subspan(events.size() / 3), got);
      expect_identical(got, want, what + ", batch " + std::to_string(batch));
    }
  }
}

}  // namespace
}  // namespace imd::vk
