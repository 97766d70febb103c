#include "pipeline/velocity_schedule.hpp"

#include <algorithm>

namespace imd {

void VelocitySchedule::run(std::span<const CornerEvent> events, const std::function<void(std::span<const CornerEvent>)>& feed,
                           const std::function<void(const VelocitySample&)>& on_sample) {
  std::size_t begin = 0;
  while (begin < events.size()) {
    if (next_ == samples_.size()) {
      feed(events.subspan(begin));
      return;
    }
    const std::int64_t t = samples_[next_].t;
    const auto end = static_cast<std::size_t>(
        std::upper_bound(events.begin() + static_cast<std::ptrdiff_t>(begin), events.end(), t,
                         [](std::int64_t time, const CornerEvent& e) { return time < e.event.t; }) -
        events.begin());
    if (end > begin) feed(events.subspan(begin, end - begin));
    begin = end;
    if (end == events.size()) return;  // the sample may still have events at its time to come
    on_sample(samples_[next_++]);
  }
}

void VelocitySchedule::finish(const std::function<void(const VelocitySample&)>& on_sample) {
  while (next_ < samples_.size()) on_sample(samples_[next_++]);
}

}  // namespace imd
