#include "eval/distance_timeline.hpp"

#include <cmath>
#include <stdexcept>

namespace imd {

DistanceTimeline::DistanceTimeline(std::int64_t bin_us) : bin_us_(bin_us) {
  if (bin_us <= 0) throw std::invalid_argument("distance timeline: the bin must be positive");
}

void DistanceTimeline::add(std::int64_t t, double distance, bool object) {
  if (!std::isfinite(distance)) return;
  if (bins_.empty()) origin_ = t - t % bin_us_;
  if (t < origin_) throw std::invalid_argument("distance timeline: events out of time order");
  const auto k = static_cast<std::size_t>((t - origin_) / bin_us_);
  while (bins_.size() <= k) bins_.push_back({origin_ + static_cast<std::int64_t>(bins_.size()) * bin_us_, 0, 0, 0, 0});
  DistanceBin& b = bins_[k];
  (object ? b.object_sum : b.background_sum) += distance;
  ++(object ? b.object : b.background);
}

}  // namespace imd
