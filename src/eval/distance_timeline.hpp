#pragma once
// The paper's Fig. 4: the mean Mahalanobis distance of background and of object flow events
// over time, in bins (50 ms by default).

#include <cstdint>
#include <vector>

namespace imd {

struct DistanceBin {
  std::int64_t t_start = 0;  // µs
  double background_sum = 0, object_sum = 0;
  std::uint64_t background = 0, object = 0;  // events
  double background_mean() const { return background ? background_sum / static_cast<double>(background) : 0; }
  double object_mean() const { return object ? object_sum / static_cast<double>(object) : 0; }
};

class DistanceTimeline {
 public:
  explicit DistanceTimeline(std::int64_t bin_us);
  // Events in time order; infinite distances (before any velocity) are left out.
  void add(std::int64_t t, double distance, bool object);
  const std::vector<DistanceBin>& bins() const { return bins_; }

 private:
  std::int64_t bin_us_, origin_ = 0;
  std::vector<DistanceBin> bins_;
};

}  // namespace imd
