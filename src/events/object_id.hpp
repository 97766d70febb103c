#pragma once
// Which object an event belongs to: 0 none (the background, ego-motion), 1..N an independently
// moving object. The simulator's truth (object_ids.imdarr) and imd run's output
// (event_objects.imdarr) are both arrays of it, one per event in event order; in the output the
// number is the object's track id (objects.csv), in the truth the simulated object's.

#include <cstdint>

namespace imd {

enum class ObjectId : std::uint32_t { none = 0 };
static_assert(sizeof(ObjectId) == 4);

}  // namespace imd
