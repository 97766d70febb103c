#pragma once
// The corner stage's output record: the event, its exact Harris score and the corner decision.

#include <cstdint>

#include "events/event.hpp"

namespace imd {

// The corner stage's output: one per input event, whether it is a corner or not.
struct CornerEvent {
  Event event;             // the input event
  std::int64_t score = 0;  // the exact integer Harris score (see corners/harris_score.hpp)
  bool corner = false;     // score above the threshold

  friend bool operator==(const CornerEvent&, const CornerEvent&) = default;  // field by field
};

}  // namespace imd
