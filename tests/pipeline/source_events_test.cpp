// Downstream records paired with the corner events they came from.

#include "pipeline/source_events.hpp"

#include <gtest/gtest.h>

#include "events/flow_event.hpp"

namespace imd {
namespace {

TEST(SourceEvents, PairsASubsequenceWithItsIndices) {
  const auto c = [](std::int64_t t, bool corner) { return CornerEvent{make_event(t, 1, 2, 1), 0, corner}; };
  const std::vector<CornerEvent> corners = {c(1, true), c(2, false), c(3, true), c(4, true), c(5, true)};
  // The tracker kept corner events 3 and 5 (indices 2 and 4); event 2 was no corner.
  const std::vector<FlowEvent> flow = {{corners[2].event, 1, 0, 0, 15}, {corners[4].event, 2, 0, 0, 16}};
  std::vector<std::size_t> indices;
  for_each_source(std::span<const CornerEvent>(corners), std::span<const FlowEvent>(flow), [](const FlowEvent& f) { return f.event; },
                  [&](std::size_t i, const FlowEvent& f) {
                    indices.push_back(i);
                    EXPECT_EQ(f.event, corners[i].event);
                  });
  EXPECT_EQ(indices, (std::vector<std::size_t>{2, 4}));
}

}  // namespace
}  // namespace imd
