// The AVX-512 path against the reference: the same score for every event, through every way it
// finds a patch (its statistics show each was taken).

#include "corners/cpu_avx512_detector.hpp"

#include <gtest/gtest.h>

#include "corners/reference_comparison.hpp"
#include "io/event_files.hpp"
#include "test_support.hpp"

namespace imd {
namespace {

#define IMD_REQUIRE_AVX512(p) \
  if (!CpuAvx512Detector::supported(p)) GTEST_SKIP() << "this CPU has no AVX-512 (F, BW, VL)"

CpuAvx512Detector::Statistics expect_avx512_same_as_reference(SensorGeometry g, const HarrisParameters& p, const EventBuffer& events,
                                                       const std::string& what, std::uint32_t refresh_period = 1u << 30) {
  CpuAvx512Detector fast(g, p, refresh_period);
  test::expect_same_as_reference(fast, g, p, events, what);
  return fast.statistics();
}

TEST(CpuAvx512Detector, MatchesTheReferenceOnDenseSyntheticEventsForManyParameters) {
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(40000, g, 11);
  for (const HarrisParameters& p :
       {HarrisParameters{}, HarrisParameters::paper(), HarrisParameters{.radius = 3, .window_events = 25, .sobel_size = 3},
        HarrisParameters{.radius = 4, .window_events = 40, .sobel_size = 3, .sigma = 1.5},
        HarrisParameters{.window_events = 121}, HarrisParameters{.window_events = 1}, HarrisParameters{.split_polarity = true}}) {
    IMD_REQUIRE_AVX512(p);
    const auto s = expect_avx512_same_as_reference(g, p, events, "l " + std::to_string(p.radius) + " q " + std::to_string(p.window_events));
    EXPECT_EQ(s.exact_fallback, 0u);
  }
}

TEST(CpuAvx512Detector, TakesEveryPathToAPatch) {
  const HarrisParameters p;
  IMD_REQUIRE_AVX512(p);
  // Dense random events make far-off guesses (bisection); a small sensor fills windows quickly.
  const SensorGeometry g{40, 30};
  const auto s = expect_avx512_same_as_reference(g, p, test::synthetic_events(30000, g, 5), "dense");
  EXPECT_GT(s.guess_exact, 0u);
  EXPECT_GT(s.guess_stepped, 0u);
  EXPECT_GT(s.searched, 0u);
  EXPECT_GT(s.all_fresh, 0u);
}

TEST(CpuAvx512Detector, ClampedAgesFallBackToExactSequenceNumbers) {
  // With a refresh period of a few dozen events, 32-bit ages are clamped constantly and sparse
  // windows need the 64-bit order: the scores must not change.
  const SensorGeometry g{64, 48};
  const EventBuffer events = test::synthetic_events(20000, g, 3);
  for (const std::uint32_t period : {1u, 7u, 50u, 1000u}) {
    const HarrisParameters p;
    IMD_REQUIRE_AVX512(p);
    const auto s = expect_avx512_same_as_reference(g, p, events, "period " + std::to_string(period), period);
    EXPECT_GT(s.exact_fallback, 0u) << period;
  }
}

TEST(CpuAvx512Detector, MatchesTheReferenceOnRealUzhSlices) {
  IMD_REQUIRE_DATA();
  IMD_REQUIRE_AVX512(HarrisParameters{});
  for (const char* slice : {"boxes_rotation", "dynamic_translation", "poster_rotation", "shapes_translation"}) {
    auto reader = open_event_reader(test::data_file(std::string("uzh_event_camera_dataset/") + slice + "/events.txt"));
    const EventBuffer events = test::read_all(*reader);
    for (const HarrisParameters& p : {HarrisParameters{}, HarrisParameters::paper()})
      expect_avx512_same_as_reference(reader->info().geometry, p, events, slice);
  }
}

TEST(CpuAvx512Detector, RejectsParametersItCannotRun) {
  EXPECT_FALSE(CpuAvx512Detector::supported(HarrisParameters{.radius = 6}));
  EXPECT_FALSE(CpuAvx512Detector::supported(HarrisParameters{.radius = 5, .sobel_size = 3}));
  EXPECT_THROW(CpuAvx512Detector(SensorGeometry{64, 48}, HarrisParameters{.radius = 7}), std::invalid_argument);
  IMD_REQUIRE_AVX512(HarrisParameters{});
  EXPECT_THROW(CpuAvx512Detector(SensorGeometry{64, 48}, HarrisParameters{}, 0), std::invalid_argument);
  EXPECT_THROW(CpuAvx512Detector(SensorGeometry{64, 48}, HarrisParameters{}, (1u << 30) + 1), std::invalid_argument);
}

}  // namespace
}  // namespace imd
