// Events and velocity samples interleaved in the order they happened.

#include "pipeline/velocity_schedule.hpp"

#include <string>

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(VelocitySchedule, SamplesComeAfterEveryEventAtOrBeforeTheirTime) {
  const std::vector<VelocitySample> samples = {{10, {1}}, {20, {2}}, {20, {3}}, {45, {4}}, {90, {5}}};
  VelocitySchedule schedule(samples);
  std::string order;
  const auto feed = [&](std::span<const CornerEvent> run) {
    for (const auto& e : run) order.append("e").append(std::to_string(e.event.t)).append(" ");
  };
  const auto on_sample = [&](const VelocitySample& s) { order.append("v").append(std::to_string(s.t)).append(" "); };
  const auto at = [](std::int64_t t) { return CornerEvent{make_event(t, 0, 0, 1), 0, true}; };
  schedule.run(std::vector<CornerEvent>{at(5), at(10), at(15), at(20)}, feed, on_sample);
  // The block ended at 20: samples at 20 wait, as more events at 20 may follow.
  EXPECT_EQ(order, "e5 e10 v10 e15 e20 ");
  schedule.run(std::vector<CornerEvent>{at(20), at(50)}, feed, on_sample);
  EXPECT_EQ(order, "e5 e10 v10 e15 e20 e20 v20 v20 v45 e50 ");
  schedule.finish(on_sample);
  EXPECT_EQ(order, "e5 e10 v10 e15 e20 e20 v20 v20 v45 e50 v90 ");
}

TEST(VelocitySchedule, PushedSamplesAreScheduledAsGivenAndLateOnesAtOnce) {
  VelocitySchedule schedule;
  std::string order;
  const auto feed = [&](std::span<const CornerEvent> run) {
    for (const auto& e : run) order.append("e").append(std::to_string(e.event.t)).append(" ");
  };
  const auto on_sample = [&](const VelocitySample& s) { order.append("v").append(std::to_string(s.t)).append(" "); };
  const auto at = [](std::int64_t t) { return CornerEvent{make_event(t, 0, 0, 1), 0, true}; };
  schedule.push({10, {1}});
  schedule.run(std::vector<CornerEvent>{at(5), at(15)}, feed, on_sample);
  EXPECT_EQ(order, "e5 v10 e15 ");
  schedule.push({12, {2}});  // arrives after an event at 15: applies from 15, before the next events
  schedule.push({30, {3}});
  schedule.run(std::vector<CornerEvent>{at(20), at(40)}, feed, on_sample);
  EXPECT_EQ(order, "e5 v10 e15 v15 e20 v30 e40 ");
  schedule.push({25, {4}});  // older than the events already run (40) and the last sample (30): applies from 40
  schedule.finish(on_sample);
  EXPECT_EQ(order, "e5 v10 e15 v15 e20 v30 e40 v40 ");
}

}  // namespace
}  // namespace imd
