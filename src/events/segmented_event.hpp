#pragma once
// The object stage's per-event output record: every input event, labelled ego-motion or
// independent motion, with the object (track) it belongs to.

#include <cstdint>

#include "events/event.hpp"
#include "events/object_id.hpp"

namespace imd {

struct SegmentedEvent {
  Event event;                           // the input event
  ObjectId object = ObjectId::none;      // its track's id (objects.csv), none for ego-motion
  std::uint8_t independent = 0;          // 1: part of a confirmed moving object
  std::uint8_t reserved[3] = {0, 0, 0};  // zero

  friend bool operator==(const SegmentedEvent& a, const SegmentedEvent& b) {
    return a.event == b.event && a.object == b.object && a.independent == b.independent;
  }
};
static_assert(sizeof(SegmentedEvent) == 24);

}  // namespace imd
