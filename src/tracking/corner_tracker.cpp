#include "tracking/corner_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace imd {

void TrackerParameters::validate() const {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("impossible tracking parameter: " + what);
  };
  require(max_distance_px > 0 && max_distance_px <= 1000, "the cluster distance D must be within (0, 1000] px");
  require(fifo_events >= 2 && fifo_events <= 100000, "a cluster keeps S within 2..100000 events");
  require(refresh_s > 0 && std::isfinite(refresh_s), "t_refresh must be a positive number of seconds");
  require(informative_events >= 2 && informative_events <= fifo_events, "m must be within 2..S");
  require(time_scale_px_per_s > 0 && std::isfinite(time_scale_px_per_s), "the time scale must be positive");
  require(max_span_s >= 0 && std::isfinite(max_span_s), "the FIFO time span must be 0 (none) or positive seconds");
  require(border_px >= 0 && border_px <= 1000, "the border must be within 0..1000 px");
  require(join_window_s >= 0 && std::isfinite(join_window_s), "the join window must be 0 (none) or positive seconds");
  require(fit_span_s >= 0 && std::isfinite(fit_span_s), "the fit's time span must be 0 (the whole FIFO) or positive seconds");
  require(fit_travel_px >= 0 && std::isfinite(fit_travel_px), "the fit's travel must be 0 (none) or positive pixels");
  require(fit_span_max_s > 0 && std::isfinite(fit_span_max_s), "the longest fit span must be positive seconds");
  require(fit_travel_px == 0 || fit_span_s == 0 || fit_span_max_s >= fit_span_s, "the longest fit span a fit travel gives must be no shorter than the fit span");
  require(fit_agreement >= 0 && std::isfinite(fit_agreement), "the fit's agreement must be 0 (no test) or positive standard deviations");
  require(fit_min_events >= 3 && fit_min_events <= fifo_events, "the fit keeps 3..S events");
  require(outlier_px >= 0 && std::isfinite(outlier_px), "the outlier distance must be 0 (none) or positive pixels");
  require(break_events >= 1 && break_events <= fit_min_events, "a change of velocity takes 1..(the fit's minimum) events off the line");
  require(span_events >= 0 && span_events <= fifo_events, "the flow's events within the fit span must be 0 (no rule) to S");
  require(drift_px >= 0 && std::isfinite(drift_px), "the drift distance must be 0 (none) or positive pixels");
  require(drift_weight > 0 && drift_weight <= 1, "the drift's weight per event must be within (0, 1]");
}

CornerTracker::CornerTracker(SensorGeometry geometry, const TrackerParameters& parameters)
    : geometry_(geometry), parameters_(parameters),
      refresh_us_(std::llround(parameters.refresh_s * 1e6)), join_window_us_(std::llround(parameters.join_window_s * 1e6)), max_span_us_(std::llround(parameters.max_span_s * 1e6)),
      still_(geometry, parameters.max_distance_px), moving_(geometry, parameters.predict_position ? 3 * parameters.max_distance_px : 0),
      fit_span_us_(std::llround(parameters.fit_span_s * 1e6)),
      tracks_flow_(parameters.fit_span_s > 0 || parameters.outlier_px > 0),
      agreement_(parameters.fit_agreement > 0 && parameters.fit_travel_px > 0 && fit_span_us_ > 0) {
  parameters.validate();
  if (!geometry.valid()) throw std::invalid_argument("impossible sensor size " + geometry.to_string());
}

CornerTracker::Grid::Grid(SensorGeometry geometry, double size)
    // Without predicted positions the moving grid is never used: one cell.
    : cell_size(size > 0 ? size : std::max(geometry.width, geometry.height) + 1.0),
      columns(static_cast<int>(std::ceil(geometry.width / cell_size)) + 1),
      rows(static_cast<int>(std::ceil(geometry.height / cell_size)) + 1),
      cells(static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows)) {}

std::size_t CornerTracker::Grid::cell_of(double x, double y) const {
  const int cx = std::clamp(static_cast<int>(x / cell_size), 0, columns - 1);
  const int cy = std::clamp(static_cast<int>(y / cell_size), 0, rows - 1);
  return static_cast<std::size_t>(cy) * columns + cx;
}

std::uint32_t CornerTracker::nearest(double x, double y, std::int64_t t) {
  // A cell is as wide as a candidate can lie from (x, y) where its grid holds it, so the 3 x 3
  // cells around (x, y) hold every candidate: fewer, wider cells measured faster than 7 x 7
  // cells D wide for the moving grid. Strictly nearer than D; ties go to the older cluster (the
  // smaller id), for determinism: the same whichever order the cells keep their probes in.
  const double D = parameters_.max_distance_px;
  Nearest best{.d2 = D * D};
  const auto joinable = [&](const Probe& c) { return join_window_us_ <= 0 || t - c.last_t <= join_window_us_; };
  const auto squared_distance = [&](double px, double py) { return (px - x) * (px - x) + (py - y) * (py - y); };
  const auto around = [&](Grid& g, const auto& visit) {
    const int cx = static_cast<int>(x / g.cell_size), cy = static_cast<int>(y / g.cell_size);
    for (int gy = std::max(0, cy - 1); gy <= std::min(g.rows - 1, cy + 1); ++gy)
      for (int gx = std::max(0, cx - 1); gx <= std::min(g.columns - 1, cx + 1); ++gx)
        visit(g.cells[static_cast<std::size_t>(gy) * g.columns + gx]);
  };
  around(still_, [&](const std::vector<Probe>& cell) {
    for (const Probe& c : cell)
      if (joinable(c)) best.consider(squared_distance(c.x, c.y), c.slot, c.id);
  });
  if (!parameters_.predict_position) return best.slot;
  around(moving_, [&](std::vector<Probe>& cell) {
    for (std::size_t i = 0; i < cell.size();) {
      const Probe& c = cell[i];
      const auto [px, py] = c.anchor.moved(c.velocity, t);
      if (std::abs(px - c.x) > 2 * D || std::abs(py - c.y) > 2 * D) {
        // Beyond the cells searched, and for good: its line moves it farther from where the grid
        // holds it as time goes on (that is where the line put it at its last event), and only an
        // event it joins would move it back. It leaves the grid (the cell's last probe takes its
        // place) until it expires.
        unplace(c.slot);
        continue;
      }
      if (joinable(c)) best.consider(squared_distance(px, py), c.slot, c.id);
      ++i;
    }
  });
  return best.slot;
}

std::optional<std::array<double, 2>> CornerTracker::offset_from_line(const Cluster& c, const Event& e) const {
  if (!c.velocity || (parameters_.outlier_px <= 0 && parameters_.drift_px <= 0)) return std::nullopt;
  const auto [lx, ly] = c.line_at(e.t);
  return std::array{e.x - lx, e.y - ly};
}

bool CornerTracker::off_line(const std::optional<std::array<double, 2>>& offset) const {
  if (parameters_.outlier_px <= 0 || !offset) return false;
  const auto [dx, dy] = *offset;
  return dx * dx + dy * dy > parameters_.outlier_px * parameters_.outlier_px;
}

CornerTracker::Probe CornerTracker::probe_of(std::uint32_t s) const {
  const Cluster& c = slots_[s].state;
  return {c.anchor, c.velocity.value_or(ImageVelocity{}), c.x, c.y, c.last_t, c.id, s};
}

void CornerTracker::place(std::uint32_t s, bool moving) {
  Slot& slot = slots_[s];
  Grid& g = grid(moving);
  slot.cell = g.cell_of(slot.state.x, slot.state.y);
  auto& cell = g.cells[slot.cell];
  slot.cell_index = cell.size();
  cell.push_back(probe_of(s));
  slot.placed = true;
  slot.moving = moving;
}

void CornerTracker::unplace(std::uint32_t s) {
  if (!slots_[s].placed) return;
  auto& cell = grid(slots_[s].moving).cells[slots_[s].cell];
  const std::size_t i = slots_[s].cell_index;
  cell[i] = cell.back();
  slots_[cell[i].slot].cell_index = i;
  cell.pop_back();
  slots_[s].placed = false;
}

void CornerTracker::touch(std::uint32_t s) {
  Slot& slot = slots_[s];
  if (newest_ == s) return;
  // Unlink (if linked), then link at the newest end.
  if (slot.older != kNone) slots_[slot.older].newer = slot.newer;
  if (slot.newer != kNone) slots_[slot.newer].older = slot.older;
  if (oldest_ == s) oldest_ = slot.newer;
  slot.older = newest_;
  slot.newer = kNone;
  if (newest_ != kNone) slots_[newest_].newer = s;
  newest_ = s;
  if (oldest_ == kNone) oldest_ = s;
}

std::uint32_t CornerTracker::create(std::int64_t t) {
  std::uint32_t s;
  if (!free_.empty()) {
    s = free_.back();
    free_.pop_back();
  } else {
    s = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back(parameters_.time_scale_px_per_s);
    fifo_.resize(fifo_.size() + static_cast<std::size_t>(parameters_.fifo_events));
    in_fit_.resize(fifo_.size());
  }
  Slot& slot = slots_[s];
  slot.state = Cluster{};
  slot.state.id = next_id_++;
  slot.state.last_t = t;
  slot.fit.clear();
  slot.recent.clear();
  slot.head = slot.since_rebase = slot.fit_skip = slot.recent_skip = slot.outlier_run = 0;
  slot.drift_x = slot.drift_y = 0;
  slot.span_us = fit_span_us_;
  slot.sum_x = slot.sum_y = 0;
  slot.older = slot.newer = kNone;
  ++active_;
  ++statistics_.clusters_created;
  return s;
}

void CornerTracker::expire(std::uint32_t s) {
  Slot& slot = slots_[s];
  unplace(s);
  oldest_ = slot.newer;
  if (oldest_ != kNone) slots_[oldest_].older = kNone;
  else newest_ = kNone;
  free_.push_back(s);
  --active_;
  ++statistics_.clusters_expired;
}

void CornerTracker::advance_to(std::int64_t t) {
  if (t < now_) throw std::invalid_argument("tracking: time went back from " + std::to_string(now_) + " to " + std::to_string(t) + " µs");
  now_ = t;
  while (oldest_ != kNone && t - slots_[oldest_].state.last_t > refresh_us_) expire(oldest_);
}

std::size_t CornerTracker::fifo_index(std::uint32_t s, int i) const {
  // head and i are each below the capacity (i at most it): one wrap at most, without a division.
  const int capacity = parameters_.fifo_events;
  int j = slots_[s].head + i;
  if (j >= capacity) j -= capacity;
  return static_cast<std::size_t>(s) * static_cast<std::size_t>(capacity) + static_cast<std::size_t>(j);
}

void CornerTracker::drop_oldest(std::uint32_t s) {
  Slot& slot = slots_[s];
  const std::size_t k = fifo_index(s, 0);
  const Event& old = fifo_[k];
  if (slot.fit_skip > 0) --slot.fit_skip;
  else if (in_fit_[k]) slot.fit.remove(old.x, old.y, old.t);
  if (slot.recent_skip > 0) --slot.recent_skip;
  else if (agreement_ && in_fit_[k]) slot.recent.remove(old.x, old.y, old.t);
  slot.sum_x -= old.x;
  slot.sum_y -= old.y;
  if (++slot.head == parameters_.fifo_events) slot.head = 0;
  --slot.state.events;
}

std::int64_t CornerTracker::span_for(const Cluster& c) const {
  if (parameters_.fit_travel_px <= 0 || !c.velocity) return fit_span_us_;
  const double speed = std::hypot(c.velocity->vx, c.velocity->vy);
  const double travel_us = std::min(parameters_.fit_travel_px / speed * 1e6, parameters_.fit_span_max_s * 1e6);
  return travel_us > static_cast<double>(fit_span_us_) ? std::llround(travel_us) : fit_span_us_;
}

int CornerTracker::fit_events_in_span(std::uint32_t s, std::int64_t t) const {
  const Slot& slot = slots_[s];
  if (fit_span_us_ == 0) return slot.fit.count();
  // The fit's events older than the span are at its front (kept to reach the fit's minimum):
  // counted from the oldest until the first within the span.
  int older = 0;
  for (int i = slot.fit_skip; i < slot.state.events; ++i) {
    const std::size_t k = fifo_index(s, i);
    if (t - fifo_[k].t <= slot.span_us) break;
    older += in_fit_[k];
  }
  return slot.fit.count() - older;
}

void CornerTracker::refit(std::uint32_t s) {
  // With its oldest event as origin, so rounding in the running sums cannot build up and the
  // sums stay small as the corner travels.
  Slot& slot = slots_[s];
  slot.fit.clear();
  slot.recent.clear();
  slot.recent_skip = std::max(slot.recent_skip, slot.fit_skip);
  for (int i = slot.fit_skip; i < slot.state.events; ++i) {
    const std::size_t k = fifo_index(s, i);
    if (!in_fit_[k]) continue;
    slot.fit.add(fifo_[k].x, fifo_[k].y, fifo_[k].t);
    if (agreement_ && i >= slot.recent_skip) slot.recent.add(fifo_[k].x, fifo_[k].y, fifo_[k].t);
  }
  slot.since_rebase = 0;
}

bool CornerTracker::drifted(Slot& slot, const std::optional<std::array<double, 2>>& offset) const {
  if (parameters_.drift_px <= 0 || !offset) return false;
  const auto [dx, dy] = *offset;
  const double w = parameters_.drift_weight;
  slot.drift_x += w * (dx - slot.drift_x);
  slot.drift_y += w * (dy - slot.drift_y);
  return slot.drift_x * slot.drift_x + slot.drift_y * slot.drift_y > parameters_.drift_px * parameters_.drift_px;
}

void CornerTracker::restart_fit(std::uint32_t s, int n) {
  Slot& slot = slots_[s];
  const int events = slot.state.events;
  slot.fit_skip = std::max(0, events - n);
  for (int i = slot.fit_skip; i < events; ++i) in_fit_[fifo_index(s, i)] = 1;
  refit(s);
  slot.outlier_run = 0;
  slot.drift_x = slot.drift_y = 0;
}

void CornerTracker::trim_recent(std::uint32_t s, std::int64_t t) {
  Slot& slot = slots_[s];
  while (slot.recent_skip < slot.state.events) {
    const std::size_t k = fifo_index(s, slot.recent_skip);
    if (slot.recent_skip >= slot.fit_skip && t - fifo_[k].t <= fit_span_us_) break;
    if (in_fit_[k]) slot.recent.remove(fifo_[k].x, fifo_[k].y, fifo_[k].t);  // in it, whether or not the fit's window has left it
    ++slot.recent_skip;
  }
}

void CornerTracker::keep_fit_if_it_agrees(std::uint32_t s) {
  Slot& slot = slots_[s];
  if (slot.fit.count() == slot.recent.count() || slot.recent.count() < parameters_.fit_min_events) return;  // nothing older, or too few to judge by
  // Least-squares slopes: the test needs no principal direction, and runs on every event.
  const std::optional<ImageVelocity> whole = slot.fit.slopes(), near = slot.recent.slopes();
  const std::optional<LineFit::VelocityCovariance> spread = slot.recent.velocity_covariance();
  if (!whole || !near || !spread) return;
  const double dx = whole->vx - near->vx, dy = whole->vy - near->vy;
  const double det = spread->var_vx * spread->var_vy - spread->cov_vxvy * spread->cov_vxvy;
  if (!(det > 0)) return;
  // The squared Mahalanobis distance of the difference, by the 2 x 2 inverse.
  const double d2 = (dx * dx * spread->var_vy - 2 * dx * dy * spread->cov_vxvy + dy * dy * spread->var_vx) / det;
  if (d2 <= parameters_.fit_agreement * parameters_.fit_agreement) return;
  slot.fit_skip = slot.recent_skip;
  refit(s);
  slot.span_us = fit_span_us_;
}

bool CornerTracker::append(std::uint32_t s, const Event& e) {
  Slot& slot = slots_[s];
  Cluster& c = slot.state;
  const int capacity = parameters_.fifo_events;
  const auto at = [&](int i) { return fifo_index(s, i); };
  // The oldest leave: one when the FIFO is full, and all older than the time span allows.
  while (c.events > 0 && (c.events == capacity || (max_span_us_ > 0 && e.t - fifo_[at(0)].t > max_span_us_))) drop_oldest(s);
  const std::optional<std::array<double, 2>> offset = offset_from_line(c, e);
  const bool outlier = off_line(offset);
  fifo_[at(c.events)] = e;
  in_fit_[at(c.events)] = !outlier;
  ++c.events;
  slot.sum_x += e.x;
  slot.sum_y += e.y;
  bool joined = !outlier;
  if (outlier && ++slot.outlier_run >= parameters_.break_events) {
    // A run of events off the line: the velocity changed. The fit restarts from the run.
    restart_fit(s, slot.outlier_run);
    joined = true;
  } else if (!outlier) {
    slot.outlier_run = 0;
    if (drifted(slot, offset)) restart_fit(s, parameters_.break_events);  // the velocity changed, within the outlier distance
    else if (++slot.since_rebase >= capacity) refit(s);
    else {
      slot.fit.add(e.x, e.y, e.t);
      if (agreement_) slot.recent.add(e.x, e.y, e.t);
    }
  }
  // The fit's window keeps the events of the last fit span, and at least the fit's minimum.
  if (fit_span_us_ > 0) {
    // A span that lengthens (the corner slowed) fills with new events: taking back events it
    // had left measured no better.
    slot.span_us = span_for(c);
    while (slot.fit.count() > parameters_.fit_min_events && slot.fit_skip < c.events - 1) {
      const std::size_t k = at(slot.fit_skip);
      if (in_fit_[k]) {
        if (e.t - fifo_[k].t <= slot.span_us) break;
        slot.fit.remove(fifo_[k].x, fifo_[k].y, fifo_[k].t);
      }
      ++slot.fit_skip;
    }
  }
  if (agreement_) {
    trim_recent(s, e.t);
    if (slot.span_us > fit_span_us_) keep_fit_if_it_agrees(s);
  }
  c.last_t = e.t;
  c.fit_start_t = fifo_[at(slot.fit_skip)].t;
  c.informative = c.events >= parameters_.informative_events;
  const bool fit_large_enough = !tracks_flow_ || slot.fit.count() >= parameters_.fit_min_events;
  c.velocity = c.informative && fit_large_enough ? slot.fit.velocity() : std::nullopt;
  if (c.velocity) {
    c.anchor = slot.fit.centroid();
    c.covariance = slot.fit.velocity_covariance().value_or(LineFit::VelocityCovariance{});
  }
  double px = parameters_.to_centroid ? slot.sum_x / c.events : e.x, py = parameters_.to_centroid ? slot.sum_y / c.events : e.y;
  if (parameters_.predict_position && c.velocity) {
    // Where the line puts it now: positions jitter, the line does not, and a prediction from here
    // moves only by the velocity since this event.
    const auto [lx, ly] = c.line_at(e.t);
    px = lx, py = ly;
  }
  // A cluster whose FIFO the time span emptied is still in its grid: placed, not events, says so.
  const bool moving = parameters_.predict_position && c.velocity;
  Grid& g = grid(moving);
  const bool moves = !slot.placed || slot.moving != moving || g.cell_of(px, py) != slot.cell;
  if (moves) unplace(s);
  c.x = px, c.y = py;
  if (moves) place(s, moving);
  else g.cells[slot.cell][slot.cell_index] = probe_of(s);  // the search reads the cell's copy
  touch(s);
  return joined;
}

void CornerTracker::process(std::span<const CornerEvent> events, std::vector<FlowEvent>& out) {
  for (const CornerEvent& ce : events) {
    if (!ce.corner) continue;
    const Event& e = ce.event;
    if (!geometry_.contains(e.x, e.y)) throw std::invalid_argument("tracking: corner event outside the sensor");
    advance_to(e.t);
    const int b = parameters_.border_px;
    if (e.x < b || e.y < b || e.x >= static_cast<int>(geometry_.width) - b || e.y >= static_cast<int>(geometry_.height) - b) {
      ++statistics_.border_events;
      continue;
    }
    ++statistics_.corner_events;
    std::uint32_t s = nearest(e.x, e.y, e.t);
    if (s == kNone) s = create(e.t);
    const bool joined = append(s, e);
    statistics_.active_sum += static_cast<double>(active_);
    const Cluster& c = slots_[s].state;
    if (!c.velocity || !joined) continue;
    const int in_span = fit_events_in_span(s, e.t);
    if (fit_span_us_ > 0 && in_span < parameters_.span_events) continue;  // not dense enough
    out.push_back({e, c.velocity->vx, c.velocity->vy, c.id, static_cast<std::uint32_t>(c.events),
                   static_cast<float>(static_cast<double>(e.t - c.fit_start_t) * 1e-6), static_cast<float>(c.covariance.var_vx),
                   static_cast<float>(c.covariance.cov_vxvy), static_cast<float>(c.covariance.var_vy), static_cast<std::uint32_t>(in_span)});
    ++statistics_.flow_events;
  }
}

std::vector<CornerTracker::Cluster> CornerTracker::active_clusters() const {
  std::vector<Cluster> alive;
  alive.reserve(active_);
  for (std::uint32_t s = oldest_; s != kNone; s = slots_[s].newer) alive.push_back(slots_[s].state);
  return alive;
}

}  // namespace imd
