#pragma once
// A faster corner backend against the reference: the same score for every event, fed in uneven
// spans to show its state carries over from one span to the next; and the reference's output.

#include <string>

#include <gtest/gtest.h>

#include "corners/cpu_reference_detector.hpp"

namespace imd::test {

// The reference's corner events for `events` on a sensor of size g.
inline std::vector<CornerEvent> reference_corners(SensorGeometry g, const HarrisParameters& p, const EventBuffer& events) {
  std::vector<CornerEvent> out;
  CpuReferenceDetector(g, p).process(events, out);
  return out;
}

inline void expect_same_as_reference(CornerDetector& candidate, SensorGeometry g, const HarrisParameters& p, const EventBuffer& events,
                                     const std::string& what) {
  const std::vector<CornerEvent> want = reference_corners(g, p, events);
  std::vector<CornerEvent> got;
  candidate.process(EventSpan(events).first(events.size() / 3), got);
  candidate.process(EventSpan(events).subspan(events.size() / 3), got);
  EXPECT_EQ(got.size(), want.size()) << what;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < std::min(got.size(), want.size()); ++i) differ += !(got[i] == want[i]);
  EXPECT_EQ(differ, 0u) << what;
}

}  // namespace imd::test
