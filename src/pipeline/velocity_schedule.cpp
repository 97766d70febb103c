#include "pipeline/velocity_schedule.hpp"

#include <algorithm>

namespace imd {

void VelocitySchedule::hand_out(const std::function<void(const VelocitySample&)>& on_sample) {
  VelocitySample sample = std::move(pending_.front());
  pending_.pop_front();
  // Only a late sample moves: one in order is handed out after every event before its time
  // and no event after it.
  sample.t = std::max({sample.t, fed_until_, handed_until_});
  handed_until_ = sample.t;
  on_sample(sample);
}

void VelocitySchedule::run(std::span<const CornerEvent> events, const std::function<void(std::span<const CornerEvent>)>& feed,
                           const std::function<void(const VelocitySample&)>& on_sample) {
  std::size_t begin = 0;
  while (begin < events.size()) {
    if (pending_.empty()) {
      feed(events.subspan(begin));
      fed_until_ = events.back().event.t;
      return;
    }
    const std::int64_t t = pending_.front().t;
    const auto end = static_cast<std::size_t>(
        std::upper_bound(events.begin() + static_cast<std::ptrdiff_t>(begin), events.end(), t,
                         [](std::int64_t time, const CornerEvent& e) { return time < e.event.t; }) -
        events.begin());
    if (end > begin) {
      feed(events.subspan(begin, end - begin));
      fed_until_ = events[end - 1].event.t;
    }
    begin = end;
    if (end == events.size()) return;  // the sample may still have events at its time to come
    hand_out(on_sample);
  }
}

void VelocitySchedule::finish(const std::function<void(const VelocitySample&)>& on_sample) {
  while (!pending_.empty()) hand_out(on_sample);
}

}  // namespace imd
