// The fast CPU path against the reference: the same score for every event.

#include "corners/cpu_fast_detector.hpp"

#include <gtest/gtest.h>

#include "corners/reference_comparison.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

void expect_fast_same_as_reference(SensorGeometry g, const HarrisParameters& p, const EventBuffer& events, const std::string& what) {
  CpuFastDetector fast(g, p);
  test::expect_same_as_reference(fast, g, p, events, what);
}

TEST(CpuFastDetector, MatchesTheReferenceOnDenseSyntheticEventsForManyParameters) {
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(40000, g, 11);
  for (const HarrisParameters& p :
       {HarrisParameters{}, HarrisParameters::paper(), HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3},
        HarrisParameters{.radius = 4, .window_events = 40, .sobel_size = 3, .sigma = 1.5},
        HarrisParameters{.window_events = 121}, HarrisParameters{.split_polarity = true}})
    expect_fast_same_as_reference(g, p, events, "l " + std::to_string(p.radius) + " q " + std::to_string(p.window_events) + " n " +
                                               std::to_string(p.sobel_size));
}

TEST(CpuFastDetector, MatchesTheReferenceOnRealUzhSlices) {
  IMD_REQUIRE_DATA();
  for (const char* slice : {"boxes_rotation", "dynamic_translation", "poster_rotation", "shapes_translation"}) {
    auto reader = open_event_reader(test::data_file(std::string("uzh_event_camera_dataset/") + slice + "/events.txt"));
    expect_fast_same_as_reference(reader->info().geometry, HarrisParameters{}, test::read_all(*reader), slice);
  }
}

}  // namespace
}  // namespace imd
