#pragma once
// The specification of the corner stage, per event and plainly written (DESIGN §2.2):
//  1. the event's pixel takes the event's sequence number (its surface is "the newest event here");
//  2. of the (2l+1)² window around it, clipped to the sensor, the q pixels with the newest events
//     form a binary patch (newest = highest sequence number, so equal timestamps are ordered by
//     arrival; pixels that never saw an event are never in the patch);
//  3. the patch's exact integer Harris score decides the corner.

#include <cstdint>
#include <vector>

#include "corners/corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

// The corner stage's specification: plain, slow, and what every other backend is checked against.
class CpuReferenceDetector : public CornerDetector {
 public:
  // Throws std::invalid_argument for impossible parameters.
  CpuReferenceDetector(SensorGeometry geometry, const HarrisParameters& parameters);
  void process(EventSpan events, std::vector<CornerEvent>& out) override;
  // The integer kernels and weights the scores are computed with.
  const HarrisTables& tables() const { return tables_; }

 private:
  SensorGeometry geometry_;
  HarrisParameters parameters_;
  HarrisTables tables_;
  std::vector<std::uint64_t> surface_;  // per polarity plane (1 or 2) x pixel: sequence number, 0 = never
  std::uint64_t sequence_ = 0;
  std::vector<std::pair<std::uint64_t, int>> candidates_;
  std::vector<std::uint8_t> patch_;
};

}  // namespace imd
