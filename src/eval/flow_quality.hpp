#pragma once
// How close flow-event velocities are to the true image velocities a simulator knows: the median
// relative error |v − v_true| / |v_true|, per label (background, object).

#include <cstdint>
#include <vector>

#include "events/ground_truth.hpp"

namespace imd {

struct FlowQuality {
  std::uint64_t flow_events = 0;
  std::uint64_t background = 0, object = 0;  // counted (true speed at least the minimum)
  double background_median_error = 0, object_median_error = 0;
  double background_p90_error = 0, object_p90_error = 0;
};

class FlowQualityMeter {
 public:
  // Relative errors are undefined for still surfaces: events slower than this are left out.
  explicit FlowQualityMeter(double min_true_speed_px_s = 1.0) : min_speed_(min_true_speed_px_s) {}
  void add(ImageVelocity estimate, ImageVelocity truth, EventLabel label);
  FlowQuality result() const;

 private:
  double min_speed_;
  std::uint64_t flow_events_ = 0;
  std::vector<float> background_, object_;
};

}  // namespace imd
