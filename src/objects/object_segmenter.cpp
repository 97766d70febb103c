#include "objects/object_segmenter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "events/time_arithmetic.hpp"

namespace imd {

namespace {

// The first multiple of `period` after t (periods count from time 0, so labels do not depend
// on where a packet starts); the clock's last representable time where that is past it.
std::int64_t next_multiple(std::int64_t t, std::int64_t period) {
  const std::int64_t q = floor_div(t, period);
  if (q >= std::numeric_limits<std::int64_t>::max() / period - 1) return std::numeric_limits<std::int64_t>::max();
  return (q + 1) * period;
}

}  // namespace

void ObjectParameters::validate() const {
  const auto fail = [](const char* what) { throw std::invalid_argument(std::string("objects: ") + what); };
  if (!(z_threshold > 0)) fail("the evidence threshold must be > 0");
  if (!(sigma_px_s >= 0)) fail("sigma must be >= 0 px/s");
  if (!(flow_label_weight >= 0)) fail("the flow label weight must be >= 0");
  if (cell_px < 1 || cell_px > 256) fail("the cell size must be 1 to 256 px");
  if (support_radius_cells < 0 || support_radius_cells > 64) fail("the support radius must be 0 to 64 cells");
  if (!(bin_s > 0) || !(window_s >= bin_s) || window_s / bin_s > 1000) fail("need 0 < bin <= window <= 1000 bins");
  if (!(min_support >= 0) || !(min_fraction >= 0 && min_fraction <= 1) || !(min_cell_evidence >= 0))
    fail("min support and min cell evidence must be >= 0, min fraction in [0, 1]");
  if (!(refresh_s > 0) || !(report_s > 0)) fail("the refresh and report periods must be > 0");
  if (!(confirm_s >= 0) || !(gap_s >= 0) || !(coast_s >= 0)) fail("confirm, gap and coast times must be >= 0");
  if (confirm_flow_events < 0 || confirm_flow_events > 1000 || !(confirm_flow_window_s > 0))
    fail("the confirming flow events must be 0 to 1000, their window > 0");
  if (!(hold_s > 0)) fail("the hold time must be > 0");
  if (!(label_delay_s >= 0) || label_delay_s > 10) fail("the label delay must be 0 to 10 s");
  if (!(reidentify_s >= 0)) fail("the re-identification time must be >= 0");
  if (!(max_normal_speed_px_s > 0)) fail("the fastest normal flow must be > 0 px/s");
  if (gate_px < 0) fail("the gate must be >= 0 px");
  if (!(max_growth_px_s >= 0)) fail("the box growth must be >= 0 px/s");
}

ObjectParameters ObjectParameters::scaled_to(SensorGeometry geometry, ObjectPixelSizesGiven given) const {
  const int k = std::max(1, static_cast<int>(std::lround(static_cast<double>(geometry.width) / 304.0)));
  ObjectParameters p = *this;
  if (!given.cell) p.cell_px = std::min(256, cell_px * k);
  if (!given.gate) p.gate_px = gate_px * k;
  if (!given.growth) p.max_growth_px_s = max_growth_px_s * k;
  return p;
}

ObjectSegmenter::ObjectSegmenter(SensorGeometry geometry, const ObjectParameters& parameters)
    : parameters_((parameters.validate(), parameters)), normal_flow_(geometry, parameters.normal_flow), grid_(geometry, parameters),
      tracker_(parameters), refresh_us_(std::max<std::int64_t>(1, microseconds(parameters.refresh_s))),
      report_us_(std::max<std::int64_t>(1, microseconds(parameters.report_s))), delay_us_(microseconds(parameters.label_delay_s)) {}

void ObjectSegmenter::set_prediction(const FlowField& field) {
  field_ = field;
  has_field_ = true;
}

float ObjectSegmenter::evidence(const Event& e, const LabelledEvent* label, bool fit, float weight) {
  float w = label && label->independent ? static_cast<float>(parameters_.flow_label_weight) : 0.0f;
  NormalFlow n;
  if (!normal_flow_.update(e, n, fit) || !has_field_ || n.speed > parameters_.max_normal_speed_px_s) return w;
  const FlowPrediction p = field_.at(e.x, e.y);
  const double along = p.mu_vx * n.nx + p.mu_vy * n.ny;
  const double variance = n.nx * n.nx * p.s_vx + 2 * n.nx * n.ny * p.s_vxvy + n.ny * n.ny * p.s_vy +
                          parameters_.sigma_px_s * parameters_.sigma_px_s;
  const double z = (n.speed - along) / std::sqrt(std::max(variance, 1e-12));
  if (std::abs(z) >= parameters_.z_threshold) w += weight;
  return w;
}

void ObjectSegmenter::label(const Event& e, int cell, std::vector<SegmentedEvent>& out) {
  SegmentedEvent s;
  s.event = e;
  const std::uint32_t track = tracker_.track_at(cell, e.x, e.y);
  if (track != 0) {
    s.object = static_cast<ObjectId>(track);
    s.independent = 1;
    tracker_.count_event(track, e.x, e.y);
    ++statistics_.independent_events;
  }
  out.push_back(s);
}

void ObjectSegmenter::decide_until(std::int64_t r, std::vector<SegmentedEvent>& out) {
  const std::int64_t due = saturating_sub(r, delay_us_);
  while (pending_first_ < pending_.size() && pending_[pending_first_].event.t <= due) {
    const Pending& p = pending_[pending_first_++];
    label(p.event, p.cell, out);
  }
  if (pending_first_ == pending_.size()) {
    pending_.clear();
    pending_first_ = 0;
  } else if (pending_first_ > pending_.size() / 2 && pending_first_ > 4096) {
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(pending_first_));
    pending_first_ = 0;
  }
}

void ObjectSegmenter::step_to(std::int64_t t, std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects) {
  if (!started_) {
    started_ = true;
    next_refresh_ = next_multiple(t, refresh_us_);
    next_report_ = next_multiple(t, report_us_);
    grid_.advance_to(t);
    return;
  }
  // Refreshes before this event, in time order; after each, the events whose delay has passed
  // are labelled and the periods they complete reported.
  while (next_refresh_ <= t && next_refresh_ != std::numeric_limits<std::int64_t>::max()) {
    if (pending_first_ == pending_.size() && tracker_.idle() && next_refresh_ / 1000 <= t / 1000 - refresh_us_) {
      // A long gap with nothing to label or track: on to the event.
      next_refresh_ = next_multiple(t - refresh_us_, refresh_us_);
      next_report_ = next_multiple(saturating_sub(saturating_sub(next_refresh_, delay_us_), report_us_), report_us_);
    }
    const std::int64_t r = next_refresh_;
    grid_.advance_to(r - 1);
    grid_.refresh();
    tracker_.update(grid_, r);
    decide_until(r, out);
    while (next_report_ <= saturating_sub(r, delay_us_) && next_report_ != std::numeric_limits<std::int64_t>::max()) {
      tracker_.report(next_report_, objects);
      next_report_ = saturating_add(next_report_, report_us_);
    }
    next_refresh_ = saturating_add(next_refresh_, refresh_us_);
  }
  grid_.advance_to(t);
}

void ObjectSegmenter::process(std::span<const CornerEvent> events, std::span<const LabelledEvent> labels,
                              std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects, std::uint32_t fit_every) {
  fit_every = std::max<std::uint32_t>(1, fit_every);
  std::size_t next_label = 0;
  for (const CornerEvent& c : events) {
    const Event& e = c.event;
    step_to(e.t, out, objects);
    last_t_ = e.t;
    const LabelledEvent* label = nullptr;
    if (next_label < labels.size() && c.corner && labels[next_label].flow.event == e) label = &labels[next_label++];
    const int cell = grid_.cell_of(e.x, e.y);
    const bool fit = fit_every == 1 || thinned_++ % fit_every == 0;
    const float w = evidence(e, label, fit, static_cast<float>(fit_every));
    grid_.add(cell, w, e.x, e.y);
    if (label && label->independent) tracker_.count_flow_label(cell, e.t, label->flow.vx, label->flow.vy);
    statistics_.evidence_events += w > 0;
    pending_.push_back({e, cell});
  }
  statistics_.events += events.size();
  statistics_.tracks = tracker_.tracks_started();
}

void ObjectSegmenter::pass(std::span<const CornerEvent> events, std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects) {
  // The label delay waits for evidence to come, and none comes now: the waiting events and
  // these are labelled from the blobs as they stand.
  decide_until(std::numeric_limits<std::int64_t>::max(), out);
  for (const CornerEvent& c : events) {
    const Event& e = c.event;
    // Between refreshes step_to only moves the grid's window, which adding nothing needs not:
    // the next refresh or evidence moves it there.
    if (!started_ || e.t >= next_refresh_) step_to(e.t, out, objects);
    last_t_ = e.t;
    label(e, grid_.cell_of(e.x, e.y), out);
  }
  statistics_.events += events.size();
}

void ObjectSegmenter::finish(std::vector<SegmentedEvent>& out, std::vector<ObjectTrack>& objects) {
  if (!started_) return;
  // On as if time went on without events, until every event is labelled and its period reported.
  const std::int64_t end = saturating_add(saturating_add(last_t_, delay_us_), report_us_);
  step_to(end, out, objects);
  decide_until(std::numeric_limits<std::int64_t>::max(), out);
  started_ = false;
}

}  // namespace imd
