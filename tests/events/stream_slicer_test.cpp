#include "events/stream_slicer.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace imd {
namespace {

EventBuffer events_at(std::initializer_list<std::int64_t> times) {
  EventBuffer out;
  for (auto t : times) out.push_back(make_event(t, 1, 2, 1));
  return out;
}

TEST(StreamSlicer, ByCountCutsConsecutiveSlicesAcrossReadBlocks) {
  const EventBuffer all = test::synthetic_events(1000, {64, 48});
  test::VectorStream stream(all, {64, 48});
  StreamSlicer slicer(stream, 7);  // a read block smaller than a slice
  EventBuffer slice, joined;
  std::vector<std::size_t> sizes;
  while (slicer.next_by_count(300, slice)) {
    sizes.push_back(slice.size());
    joined.insert(joined.end(), slice.begin(), slice.end());
  }
  EXPECT_EQ(sizes, (std::vector<std::size_t>{300, 300, 300, 100}));
  EXPECT_EQ(joined, all);
}

TEST(StreamSlicer, ByTimeGivesHalfOpenBackToBackWindowsIncludingEmptyOnes) {
  test::VectorStream stream(events_at({100, 105, 109, 110, 135, 139}), {4, 4});
  StreamSlicer slicer(stream, 2);
  EventBuffer slice;
  std::vector<std::vector<std::int64_t>> windows;
  std::vector<std::int64_t> starts;
  while (slicer.next_by_time(10, slice)) {
    std::vector<std::int64_t> ts;
    for (const auto& e : slice) ts.push_back(e.t);
    windows.push_back(ts);
    starts.push_back(slicer.last_window_start());
  }
  // [100,110) [110,120) [120,130) [130,140)
  EXPECT_EQ(windows, (std::vector<std::vector<std::int64_t>>{{100, 105, 109}, {110}, {}, {135, 139}}));
  EXPECT_EQ(starts, (std::vector<std::int64_t>{100, 110, 120, 130}));
}

TEST(StreamSlicer, ByTimeHonoursAnOrigin) {
  test::VectorStream stream(events_at({5, 12, 25}), {4, 4});
  StreamSlicer slicer(stream);
  slicer.set_origin(0);
  EventBuffer slice;
  std::vector<std::size_t> sizes;
  while (slicer.next_by_time(10, slice)) sizes.push_back(slice.size());
  EXPECT_EQ(sizes, (std::vector<std::size_t>{1, 1, 1}));
}

TEST(StreamSlicer, RejectsImpossibleSliceSizes) {
  test::VectorStream stream({}, {4, 4});
  StreamSlicer slicer(stream);
  EventBuffer slice;
  EXPECT_THROW(slicer.next_by_count(0, slice), std::invalid_argument);
  EXPECT_THROW(slicer.next_by_time(0, slice), std::invalid_argument);
  EXPECT_FALSE(slicer.next_by_count(5, slice));
}

}  // namespace
}  // namespace imd
