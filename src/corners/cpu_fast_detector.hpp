#pragma once
// A faster CPU path for the corner stage, giving exactly the reference's scores: the window is
// gathered row by row with the clipping worked out once, the q newest pixels are found by a
// selection (not a sort), the patch is kept as one bit mask per row, and the separable Sobel
// sums come from tables indexed by n-bit slices of those masks.

#include <array>
#include <cstdint>
#include <vector>

#include "corners/cpu_corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

class CpuFastDetector : public CpuCornerDetector {
 public:
  CpuFastDetector(SensorGeometry geometry, const HarrisParameters& parameters);
  void process(EventSpan events, std::vector<CornerEvent>& out) override;
  void score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) override;
  void import_surface(const std::uint64_t* numbers, std::uint64_t applied) override;

 protected:
  Surface surface() const override;

 private:
  std::int64_t score(const std::uint32_t* rows) const;
  // Applies events[i] to the surface and returns its score.
  std::int64_t apply_and_score(const Event& e);
  void apply(const Event& e);

  SensorGeometry geometry_;
  HarrisParameters parameters_;
  HarrisTables tables_;
  std::vector<std::uint64_t> surface_;
  std::uint64_t sequence_ = 0;
  std::vector<std::int32_t> smooth_sum_, derivative_sum_;  // per n-bit row slice
  std::vector<std::int32_t> smooth_, derivative_;          // the 1-D kernels
  std::vector<std::uint64_t> values_;                      // the window's sequence numbers
};

}  // namespace imd
