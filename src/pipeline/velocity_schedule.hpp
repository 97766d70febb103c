#pragma once
// Interleaves time-ordered events with velocity samples: a stage fed events up to each
// sample's time, then told of the sample, sees both in the order they happened. Samples are
// given all at once (a recording) or pushed as they arrive (a live robot); one pushed after
// later events were already run takes effect at once, stamped with the newest of them, since
// the stages cannot go back in time.

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "events/corner_event.hpp"

namespace imd {

class VelocitySchedule {
 public:
  VelocitySchedule() = default;
  explicit VelocitySchedule(const std::vector<VelocitySample>& samples) : pending_(samples.begin(), samples.end()) {}
  void push(VelocitySample sample) { pending_.push_back(std::move(sample)); }
  // Calls feed(run) with consecutive runs of `events`, and between them on_sample(s) for every
  // sample whose time is reached: all events at or before s.t come before it. Samples after
  // the last event wait for the next call.
  void run(std::span<const CornerEvent> events, const std::function<void(std::span<const CornerEvent>)>& feed,
           const std::function<void(const VelocitySample&)>& on_sample);
  // The samples left after the last event (call at the end of the input).
  void finish(const std::function<void(const VelocitySample&)>& on_sample);

 private:
  void hand_out(const std::function<void(const VelocitySample&)>& on_sample);
  std::deque<VelocitySample> pending_;  // in time order, not yet handed out
  std::int64_t fed_until_ = std::numeric_limits<std::int64_t>::min();     // the newest event fed
  std::int64_t handed_until_ = std::numeric_limits<std::int64_t>::min();  // the newest sample handed out
};

}  // namespace imd
