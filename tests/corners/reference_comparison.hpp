#pragma once
// A faster corner backend against the reference: the same score for every event, fed in uneven
// spans to show its state carries over from one span to the next.

#include <string>

#include <gtest/gtest.h>

#include "corners/cpu_reference_detector.hpp"

namespace imd::test {

inline void expect_same_as_reference(CornerDetector& candidate, SensorGeometry g, const HarrisParameters& p, const EventBuffer& events,
                                     const std::string& what) {
  CpuReferenceDetector reference(g, p);
  std::vector<CornerEvent> want, got;
  reference.process(events, want);
  candidate.process(EventSpan(events).first(events.size() / 3), got);
  candidate.process(EventSpan(events).subspan(events.size() / 3), got);
  EXPECT_EQ(got.size(), want.size()) << what;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < std::min(got.size(), want.size()); ++i) differ += !(got[i] == want[i]);
  EXPECT_EQ(differ, 0u) << what;
}

}  // namespace imd::test
