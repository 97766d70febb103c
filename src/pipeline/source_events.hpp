#pragma once
// Which corner event each downstream record came from. The tracking and classification stages
// keep some corner events and drop others, in order, so their records are a subsequence of the
// corner events: one walk over both pairs them up (to look up per-event truth, say).

#include <cstddef>
#include <span>

#include "events/corner_event.hpp"

namespace imd {

// Calls fn(i, record) for each record, i being the index of its corner event in `corners`.
template <typename Record, typename EventOf, typename Fn>
void for_each_source(std::span<const CornerEvent> corners, std::span<const Record> records, EventOf event_of, Fn fn) {
  std::size_t r = 0;
  for (std::size_t i = 0; i < corners.size() && r < records.size(); ++i)
    if (corners[i].corner && event_of(records[r]) == corners[i].event) fn(i, records[r++]);
}

}  // namespace imd
