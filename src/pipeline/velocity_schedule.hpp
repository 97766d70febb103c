#pragma once
// Interleaves time-ordered events with velocity samples: a stage fed events up to each
// sample's time, then told of the sample, sees both in the order they happened.

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "events/corner_event.hpp"

namespace imd {

class VelocitySchedule {
 public:
  explicit VelocitySchedule(const std::vector<VelocitySample>& samples) : samples_(samples) {}
  // Calls feed(run) with consecutive runs of `events`, and between them on_sample(s) for every
  // sample whose time is reached: all events at or before s.t come before it. Samples after
  // the last event wait for the next call.
  void run(std::span<const CornerEvent> events, const std::function<void(std::span<const CornerEvent>)>& feed,
           const std::function<void(const VelocitySample&)>& on_sample);
  // The samples left after the last event (call at the end of the input).
  void finish(const std::function<void(const VelocitySample&)>& on_sample);

 private:
  const std::vector<VelocitySample>& samples_;
  std::size_t next_ = 0;
};

}  // namespace imd
