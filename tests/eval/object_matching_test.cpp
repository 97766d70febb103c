// Tracks against true objects period by period, with a planted identity switch, a planted false
// track and a planted miss, each counted by hand.

#include "eval/object_matching.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

namespace imd {
namespace {

ObjectBox truth_box(std::uint32_t id, std::int64_t t, int x0, int y0, int x1, int y1) { return {id, {t, x0, y0, x1, y1}}; }
ObjectTrack track_row(std::int64_t t, std::uint32_t id, TrackState state, int x0, int y0, int x1, int y1) {
  ObjectTrack o;
  o.t = t, o.id = id, o.state = state, o.x_min = x0, o.y_min = y0, o.x_max = x1, o.y_max = y1;
  o.confidence = 1;
  return o;
}

TEST(ObjectMatching, CountsSwitchesFalseTracksAndMisses) {
  // Object 1 at (10..19, 10..19) in the periods starting 0, 10, 20, 30 and 40 ms.
  std::vector<ObjectBox> truth;
  for (std::int64_t t = 0; t <= 40000; t += 10000) truth.push_back(truth_box(1, t, 10, 10, 19, 19));
  const auto C = TrackState::confirmed;
  const std::vector<ObjectTrack> tracks = {
      track_row(10000, 5, C, 10, 10, 19, 19),      // period 0-10 ms: track 5
      track_row(10000, 9, C, 100, 100, 110, 110),  // a confirmed track never on the object: false
      track_row(10000, 11, TrackState::tentative, 10, 10, 19, 19),  // tentative: neither matched nor false
      track_row(20000, 5, C, 10, 10, 19, 19),
      track_row(30000, 7, C, 10, 10, 19, 19),      // period 20-30 ms: track 7, an identity switch
      track_row(30000, 5, TrackState::lost, 10, 10, 19, 19),  // lost: not matched
      track_row(40000, 7, C, 12, 10, 21, 19),      // shifted 2 px: IoU 80 / 120, still matched
      // period 40-50 ms: no row, a miss
  };
  const ObjectMatching m = match_objects(truth, tracks);
  EXPECT_EQ(m.period_us, 10000);
  EXPECT_EQ(m.present_periods, 5u);
  EXPECT_EQ(m.matched_periods, 4u);
  EXPECT_EQ(m.misses, 1u);
  EXPECT_DOUBLE_EQ(m.success_rate, 0.8);
  EXPECT_EQ(m.identity_switches, 1u);
  EXPECT_EQ(m.confirmed_tracks, 3u);
  EXPECT_EQ(m.false_tracks, std::vector<std::uint32_t>{9});
  ASSERT_EQ(m.periods.size(), 5u);
  EXPECT_EQ(m.periods[0].track, 5u);
  EXPECT_EQ(m.periods[2].track, 7u);
  EXPECT_TRUE(m.periods[2].identity_switch);
  EXPECT_FALSE(m.periods[3].identity_switch);
  EXPECT_DOUBLE_EQ(m.periods[3].iou, 80.0 / 120.0);
  EXPECT_EQ(m.periods[4].track, 0u);
  ASSERT_EQ(m.objects.size(), 1u);
  EXPECT_EQ(m.objects[0].identity_switches, 1u);
  EXPECT_EQ(m.track_for(1, 0, 30000), 7u) << "the latest match in the window";
  EXPECT_EQ(m.track_for(1, 0, 20000), 5u);
  EXPECT_EQ(m.track_for(1, 40000, 50000), 0u) << "a miss has no track";
  EXPECT_EQ(m.track_for(2, 0, 50000), 0u);
}

TEST(ObjectMatching, OneToOneByHighestIouAndHalfAtLeast) {
  // Two overlapping objects, 1 at x 10..19 and 2 at x 11..20. Track 1 is object 2's box (IoU 1;
  // with object 1 90 / 110), track 2 at x 8..17 (object 1 80 / 120, object 2 70 / 130). By
  // highest IoU first object 2 takes track 1 and object 1 track 2; taking object 1's best first
  // would have given it track 1 and object 2 the poorer track 2.
  const std::vector<ObjectBox> truth = {truth_box(1, 0, 10, 0, 19, 9), truth_box(2, 0, 11, 0, 20, 9)};
  const auto C = TrackState::confirmed;
  const std::vector<ObjectTrack> tracks = {track_row(10000, 1, C, 11, 0, 20, 9), track_row(10000, 2, C, 8, 0, 17, 9)};
  ObjectMatching m = match_objects(truth, tracks);
  ASSERT_EQ(m.periods.size(), 2u);
  EXPECT_EQ(m.periods[0].object, 1u);
  EXPECT_EQ(m.periods[0].track, 2u);
  EXPECT_DOUBLE_EQ(m.periods[0].iou, 80.0 / 120.0);
  EXPECT_EQ(m.periods[1].track, 1u);
  EXPECT_DOUBLE_EQ(m.periods[1].iou, 1.0);
  EXPECT_TRUE(m.false_tracks.empty());
  // A track 5 px off a 10 px box has IoU 50 / 150: no match, and it is a false track.
  m = match_objects({truth_box(1, 0, 0, 0, 9, 9)}, {track_row(10000, 3, C, 5, 0, 14, 9)});
  EXPECT_EQ(m.periods[0].track, 0u);
  EXPECT_EQ(m.misses, 1u);
  EXPECT_EQ(m.false_tracks, std::vector<std::uint32_t>{3});
  EXPECT_THROW(match_objects(truth, tracks, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace imd
