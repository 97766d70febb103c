#pragma once
// The corner stage's output record: the event, its exact Harris score and the corner decision.

#include <cstdint>

#include "events/event.hpp"

namespace imd {

struct CornerEvent {
  Event event;
  std::int64_t score = 0;  // the exact integer Harris score (see corners/harris_score.hpp)
  bool corner = false;     // score above the threshold

  friend bool operator==(const CornerEvent&, const CornerEvent&) = default;
};

}  // namespace imd
