#include "pipeline/velocity_schedule.hpp"

#include <algorithm>

namespace imd {

void VelocitySchedule::hand_out(const std::function<void(const VelocitySample&)>& on_sample) {
  const VelocitySample sample = std::move(pending_.front());
  pending_.pop_front();
  on_sample(sample);
}

void VelocitySchedule::run(std::span<const CornerEvent> events, const std::function<void(std::span<const CornerEvent>)>& feed,
                           const std::function<void(const VelocitySample&)>& on_sample) {
  std::size_t begin = 0;
  while (begin < events.size()) {
    if (pending_.empty()) {
      feed(events.subspan(begin));
      return;
    }
    const std::int64_t t = pending_.front().t;
    const auto end = static_cast<std::size_t>(
        std::upper_bound(events.begin() + static_cast<std::ptrdiff_t>(begin), events.end(), t,
                         [](std::int64_t time, const CornerEvent& e) { return time < e.event.t; }) -
        events.begin());
    if (end > begin) feed(events.subspan(begin, end - begin));
    begin = end;
    if (end == events.size()) return;  // the sample may still have events at its time to come
    hand_out(on_sample);
  }
}

void VelocitySchedule::finish(const std::function<void(const VelocitySample&)>& on_sample) {
  while (!pending_.empty()) hand_out(on_sample);
}

}  // namespace imd
