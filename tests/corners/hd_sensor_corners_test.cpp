// The CPU corner paths at Prophesee's sensor sizes, 640x480 and 1280x720, against the reference:
// the same corner event for every input event, on the real Gen3 and Gen4 recordings and on the
// simulated presets of those sizes, the portable and AVX-512 paths and the strips on 2 and 3
// threads in packets, fed in uneven spans (as tests/corners/reference_comparison.hpp does).

#include <gtest/gtest.h>

#include "corners/cpu_avx512_detector.hpp"
#include "corners/cpu_fast_detector.hpp"
#include "corners/reference_comparison.hpp"
#include "corners/strip_threaded_detector.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

struct SizedEvents {
  std::string what;
  SensorGeometry geometry;
  EventBuffer events;
};

// Fed in packets of `packet` events, then compared event for event.
void expect_corners_as_reference(CornerDetector& candidate, const SizedEvents& input, std::size_t packet,
                                 const std::vector<CornerEvent>& want, const std::string& what) {
  std::vector<CornerEvent> got;
  const EventSpan all(input.events);
  for (std::size_t i = 0; i < all.size(); i += packet) candidate.process(all.subspan(i, std::min(packet, all.size() - i)), got);
  ASSERT_EQ(got.size(), want.size()) << input.what << ": " << what;
  std::size_t differ = 0, first = got.size();
  for (std::size_t i = 0; i < got.size(); ++i)
    if (!(got[i] == want[i]) && differ++ == 0) first = i;
  EXPECT_EQ(differ, 0u) << input.what << ": " << what << ": first difference at event " << first;
}

void expect_every_cpu_path_as_reference(const SizedEvents& input) {
  const HarrisParameters p;
  ASSERT_GT(input.events.size(), 50000u) << input.what;
  const std::vector<CornerEvent> want = test::reference_corners(input.geometry, p, input.events);
  std::size_t corners = 0;
  for (const CornerEvent& c : want) corners += c.corner;
  EXPECT_GT(corners, 100u) << input.what << ": the comparison covers corner decisions too";
  {
    CpuFastDetector portable(input.geometry, p);
    expect_corners_as_reference(portable, input, input.events.size() / 3 + 1, want, "portable");
  }
  if (CpuAvx512Detector::supported(p)) {
    CpuAvx512Detector avx512(input.geometry, p);
    expect_corners_as_reference(avx512, input, input.events.size() / 3 + 1, want, "AVX-512");
    // Ages refreshed every 4096 events: the clamped ages' exact fallback, many times over.
    CpuAvx512Detector refreshed(input.geometry, p, 4096);
    expect_corners_as_reference(refreshed, input, 65536, want, "AVX-512, ages refreshed every 4096 events");
  }
  for (const unsigned threads : {2u, 3u})
    for (const std::size_t packet : {std::size_t{4096}, std::size_t{65536}}) {
      StripThreadedDetector strips(input.geometry, p, threads);
      expect_corners_as_reference(strips, input, packet, want, std::to_string(threads) + " strips, packets of " + std::to_string(packet));
    }
}

TEST(HdSensorCorners, EveryCpuPathMatchesTheReferenceOnTheSimulatedHdPresets) {
  expect_every_cpu_path_as_reference({"test-hd-640, 30 ms", {640, 480}, test::simulated_events("test-hd-640", 0.03)});
  expect_every_cpu_path_as_reference({"test-hd-1280, 20 ms", {1280, 720}, test::simulated_events("test-hd-1280", 0.02)});
}

TEST(HdSensorCorners, EveryCpuPathMatchesTheReferenceOnPropheseesGen3AndGen4Recordings) {
  IMD_REQUIRE_DATA();
  // Gen3 (640x480, its first 100,000 events) and Gen4 (1280x720, all 219,596 events in 8.8 ms).
  auto gen3 = open_event_reader(test::data_file("prophesee_raw/expelliarmus_evt2_sample.raw"));
  ASSERT_EQ(gen3->info().geometry, (SensorGeometry{640, 480}));
  EventBuffer first(100000);
  first.resize(gen3->read(first));
  expect_every_cpu_path_as_reference({"Gen3 EVT 2.0 sample", {640, 480}, std::move(first)});
  auto gen4 = open_event_reader(test::data_file("prophesee_raw/expelliarmus_evt3_sample.raw"));
  ASSERT_EQ(gen4->info().geometry, (SensorGeometry{1280, 720}));
  expect_every_cpu_path_as_reference({"Gen4 EVT 3.0 sample", {1280, 720}, test::read_all(*gen4, 65536)});
}

}  // namespace
}  // namespace imd
