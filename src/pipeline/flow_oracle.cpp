#include "pipeline/flow_oracle.hpp"

#include <stdexcept>

namespace imd {

void FlowOracle::begin_packet(std::span<const ImageVelocity> velocities) {
  velocities_ = velocities;
  next_ = 0;
}

void FlowOracle::apply(std::span<const CornerEvent> corners, std::span<FlowEvent> flow) {
  // The overlapped pipeline hands over the packet so far: its corner events are a prefix of the packet's.
  if (corners.size() > velocities_.size()) throw std::logic_error("oracle: the packet's truth does not match its events");
  for (FlowEvent& f : flow) {
    std::size_t i = next_;
    while (i < corners.size() && !(corners[i].corner && corners[i].event == f.event)) ++i;
    if (i == corners.size()) throw std::logic_error("oracle: a flow event not among the packet's corner events");
    next_ = i + 1;
    f.vx = velocities_[i].vx;
    f.vy = velocities_[i].vy;
  }
}

}  // namespace imd
