#include "pipeline/flow_oracle.hpp"

#include <stdexcept>

namespace imd {

namespace {
constexpr int kCell = 8;          // px
constexpr int kReachCells = 4;    // an object event looks this many cells around for background
constexpr std::int64_t kFreshUs = 50000;
}  // namespace

OracleKind parse_oracle(const std::string& name) {
  if (name == "none") return OracleKind::none;
  if (name == "flow") return OracleKind::flow;
  if (name == "mean") return OracleKind::mean;
  throw std::invalid_argument("oracle \"" + name + "\": expected none, flow or mean");
}

FlowOracle::FlowOracle(OracleKind kind, SensorGeometry g)
    : kind_(kind), columns_(static_cast<int>(g.width + kCell - 1) / kCell), rows_(static_cast<int>(g.height + kCell - 1) / kCell),
      cells_(static_cast<std::size_t>(columns_) * static_cast<std::size_t>(rows_)) {}

void FlowOracle::begin_packet(std::span<const EventLabel> labels, std::span<const ImageVelocity> velocities) {
  labels_ = labels;
  velocities_ = velocities;
  next_ = 0;
}

void FlowOracle::note_background(const CornerEvent& e, ImageVelocity v) {
  cells_[static_cast<std::size_t>(e.event.y / kCell) * static_cast<std::size_t>(columns_) + e.event.x / kCell] = {v, e.event.t};
}

const FlowOracle::Cell* FlowOracle::ego_near(int x, int y, std::int64_t t) const {
  const int cx = x / kCell, cy = y / kCell;
  for (int r = 0; r <= kReachCells; ++r) {
    const Cell* best = nullptr;
    for (int gy = cy - r; gy <= cy + r; ++gy)
      for (int gx = cx - r; gx <= cx + r; ++gx) {
        if (gx < 0 || gy < 0 || gx >= columns_ || gy >= rows_ || (std::abs(gx - cx) != r && std::abs(gy - cy) != r)) continue;
        const Cell& c = cells_[static_cast<std::size_t>(gy) * static_cast<std::size_t>(columns_) + static_cast<std::size_t>(gx)];
        if (t - c.t <= kFreshUs && (!best || c.t > best->t)) best = &c;
      }
    if (best) return best;
  }
  return nullptr;
}

void FlowOracle::apply(std::span<const CornerEvent> corners, std::span<FlowEvent> flow, MahalanobisClassifier& classifier) {
  if (kind_ == OracleKind::none) return;
  if (labels_.size() != corners.size() || velocities_.size() != corners.size())
    throw std::logic_error("oracle: the packet's truth does not match its events");
  for (FlowEvent& f : flow) {
    // Walk the packet to this flow event's own corner event, noting the background on the way.
    std::size_t i = next_;
    for (; i < corners.size(); ++i) {
      if (labels_[i] == EventLabel::background) note_background(corners[i], velocities_[i]);
      if (corners[i].corner && corners[i].event == f.event) break;
    }
    if (i == corners.size()) throw std::logic_error("oracle: a flow event not among the packet's corner events");
    next_ = i + 1;
    if (kind_ == OracleKind::flow) {
      f.vx = velocities_[i].vx;
      f.vy = velocities_[i].vy;
      continue;
    }
    const std::optional<FlowPrediction> p = classifier.prediction(f);
    if (!p) continue;
    ImageVelocity ego = velocities_[i];
    if (labels_[i] == EventLabel::object) {
      const Cell* c = ego_near(f.event.x, f.event.y, f.event.t);
      if (!c) continue;  // no background truth near: the model's mean stays
      ego = c->v;
    }
    f.vx = static_cast<float>(f.vx - ego.vx + p->mu_vx);
    f.vy = static_cast<float>(f.vy - ego.vy + p->mu_vy);
  }
}

}  // namespace imd
