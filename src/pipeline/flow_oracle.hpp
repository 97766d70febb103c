#pragma once
// Oracles for attribution on simulated recordings, which know each event's true image
// velocity: how good would detection be with perfect flow, or with a perfect ego-motion mean?
//   flow: each flow event's velocity is replaced by its true velocity (the model unchanged);
//   mean: the prediction's mean is replaced by the true ego-motion flow at the event (its own
//         true velocity on the background; on the object, that of the most recent background
//         events around it), the predicted covariance kept. It is applied as a shift of the
//         flow event's velocity by (model mean − true ego flow), which gives the same distance.
// What remains of the gap with the flow oracle is the model's; with the mean oracle, the flow's.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "classify/mahalanobis_classifier.hpp"
#include "events/corner_event.hpp"
#include "events/flow_event.hpp"
#include "events/ground_truth.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

enum class OracleKind { none, flow, mean };
OracleKind parse_oracle(const std::string& name);  // "none", "flow", "mean"

class FlowOracle {
 public:
  FlowOracle(OracleKind kind, SensorGeometry geometry);
  // The truth of the next packet's events, one per event, before the pipeline runs it.
  void begin_packet(std::span<const EventLabel> labels, std::span<const ImageVelocity> velocities);
  // Rewrites a run of the packet's flow events (in order); `corners` are the packet's corner
  // events, one per input event.
  void apply(std::span<const CornerEvent> corners, std::span<FlowEvent> flow, MahalanobisClassifier& classifier);

 private:
  struct Cell {
    ImageVelocity v;
    std::int64_t t = INT64_MIN;
  };
  void note_background(const CornerEvent& e, ImageVelocity v);
  const Cell* ego_near(int x, int y, std::int64_t t) const;
  OracleKind kind_;
  int columns_, rows_;
  std::vector<Cell> cells_;  // latest background truth per 8 x 8 px cell
  std::span<const EventLabel> labels_;
  std::span<const ImageVelocity> velocities_;
  std::size_t next_ = 0;  // packet events walked so far
};

}  // namespace imd
