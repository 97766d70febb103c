#include "objects/object_tracker.hpp"

#include <algorithm>
#include <cmath>

#include "events/time_arithmetic.hpp"

namespace imd {

namespace {

// A track's velocity follows its flow events' with this time constant (each event weighs at
// least 5 %).
constexpr double kVelocityTimeConstantS = 0.03;

double overlap(double ax0, double ay0, double ax1, double ay1, double bx0, double by0, double bx1, double by1) {
  const double w = std::min(ax1, bx1) - std::max(ax0, bx0) + 1, h = std::min(ay1, by1) - std::max(ay0, by0) + 1;
  return w > 0 && h > 0 ? w * h : 0;
}

// How far ahead a track's box is carried by its velocity, s: at most 30 ms, so that an object
// that stopped (its last velocity still the motion's) is found where it stopped.
double prediction_s(std::int64_t t, std::int64_t last_update) {
  return std::min(0.03, 1e-6 * static_cast<double>(t - last_update));
}

}  // namespace

ObjectTracker::ObjectTracker(const ObjectParameters& parameters)
    : parameters_(parameters), confirm_us_(microseconds(parameters.confirm_s)), gap_us_(microseconds(parameters.gap_s)),
      coast_us_(microseconds(parameters.coast_s)), flow_window_us_(microseconds(parameters.confirm_flow_window_s)),
      hold_us_(microseconds(parameters.hold_s)), reidentify_us_(microseconds(parameters.reidentify_s)) {}

void ObjectTracker::count_flow_label(int cell, std::int64_t t, double vx, double vy) {
  if (static_cast<std::size_t>(cell) >= cell_blob_.size() || cell_blob_[static_cast<std::size_t>(cell)] < 0) return;
  Track* tr = find(blobs_[static_cast<std::size_t>(cell_blob_[static_cast<std::size_t>(cell)])].track);
  if (!tr) return;
  const double dt = tr->flow_labels.empty() ? 0 : 1e-6 * static_cast<double>(t - tr->flow_labels.back());
  const double a = tr->has_velocity ? std::min(1.0, dt / kVelocityTimeConstantS + 0.05) : 1.0;
  tr->vx += a * (vx - tr->vx);
  tr->vy += a * (vy - tr->vy);
  tr->has_velocity = true;
  tr->flow_labels.push_back(t);
  // Only the latest confirm_flow_events are ever needed.
  const auto keep = static_cast<std::size_t>(std::max(1, parameters_.confirm_flow_events));
  if (tr->flow_labels.size() > keep) tr->flow_labels.erase(tr->flow_labels.begin());
}

ObjectTracker::Track* ObjectTracker::find(std::uint32_t id) {
  for (Track& t : tracks_)
    if (t.id == id) return &t;
  return nullptr;
}

void ObjectTracker::find_blobs(const SupportGrid& grid) {
  const int columns = grid.columns(), rows = grid.rows();
  rows_ = rows;
  const std::vector<std::uint8_t>& active = grid.active();
  cell_blob_.assign(active.size(), -1);
  blobs_.clear();
  const double cell = parameters_.cell_px;
  for (int start = 0; start < static_cast<int>(active.size()); ++start) {
    if (!active[static_cast<std::size_t>(start)] || cell_blob_[static_cast<std::size_t>(start)] >= 0) continue;
    Blob b{start % columns, start / columns, start % columns, start / columns};
    const int index = static_cast<int>(blobs_.size());
    stack_.assign(1, start);
    cell_blob_[static_cast<std::size_t>(start)] = index;
    while (!stack_.empty()) {
      const int c = stack_.back();
      stack_.pop_back();
      const int col = c % columns, row = c / columns;
      b.c_min = std::min(b.c_min, col);
      b.c_max = std::max(b.c_max, col);
      b.r_min = std::min(b.r_min, row);
      b.r_max = std::max(b.r_max, row);
      const double w = grid.cell_evidence(c);
      const SupportGrid::PixelBox box = grid.evidence_box(c);
      if (box.x1 >= box.x0) {
        b.x0 = std::min<int>(b.x0, box.x0);
        b.y0 = std::min<int>(b.y0, box.y0);
        b.x1 = std::max<int>(b.x1, box.x1);
        b.y1 = std::max<int>(b.y1, box.y1);
      }
      b.evidence += w;
      b.sum_x += w * (col + 0.5) * cell;
      b.sum_y += w * (row + 0.5) * cell;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int r2 = row + dr, c2 = col + dc;
          if (r2 < 0 || r2 >= rows || c2 < 0 || c2 >= columns) continue;
          const int n = r2 * columns + c2;
          if (!active[static_cast<std::size_t>(n)] || cell_blob_[static_cast<std::size_t>(n)] >= 0) continue;
          cell_blob_[static_cast<std::size_t>(n)] = index;
          stack_.push_back(n);
        }
    }
    blobs_.push_back(b);
  }
}

void ObjectTracker::update(const SupportGrid& grid, std::int64_t t) {
  find_blobs(grid);
  const double cell = parameters_.cell_px, gate = parameters_.gate_px;
  // Each blob joins the track whose predicted box, grown by the gate, it overlaps most.
  for (Blob& b : blobs_) {
    const double bx0 = b.c_min * cell, by0 = b.r_min * cell, bx1 = (b.c_max + 1) * cell - 1, by1 = (b.r_max + 1) * cell - 1;
    double best = 0;
    for (const Track& tr : tracks_) {
      const double dt = prediction_s(t, tr.last_update);
      const double sx = tr.vx * dt, sy = tr.vy * dt;
      const double o = overlap(bx0, by0, bx1, by1, tr.x_min + sx - gate, tr.y_min + sy - gate, tr.x_max + sx + gate, tr.y_max + sy + gate);
      // Ties go to the older track (lower id).
      if (o > best || (o == best && o > 0 && tr.id < b.track)) {
        best = o;
        b.track = tr.id;
      }
    }
    if (b.track == 0) {
      Track tr;
      tr.id = next_id_++;
      tr.first_support = tr.last_support = tr.last_update = t;
      tr.x_min = bx0;
      tr.y_min = by0;
      tr.x_max = bx1;
      tr.y_max = by1;
      tr.cx = b.evidence > 0 ? b.sum_x / b.evidence : (bx0 + bx1) / 2;
      tr.cy = b.evidence > 0 ? b.sum_y / b.evidence : (by0 + by1) / 2;
      tracks_.push_back(tr);
      b.track = tr.id;
      b.starts_track = true;
    }
  }
  for (Track& tr : tracks_) {
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300, evidence = 0, sum_x = 0, sum_y = 0;
    bool supported = false, created = false;
    for (const Blob& b : blobs_) {
      if (b.track != tr.id) continue;
      if (b.starts_track) {
        created = true;
        break;
      }
      supported = true;
      x0 = std::min(x0, b.c_min * cell);
      y0 = std::min(y0, b.r_min * cell);
      x1 = std::max(x1, (b.c_max + 1) * cell - 1);
      y1 = std::max(y1, (b.r_max + 1) * cell - 1);
      evidence += b.evidence;
      sum_x += b.sum_x;
      sum_y += b.sum_y;
    }
    if (created) continue;
    if (supported) {
      tr.cx = evidence > 0 ? sum_x / evidence : (x0 + x1) / 2;
      tr.cy = evidence > 0 ? sum_y / evidence : (y0 + y1) / 2;
      // The box moves with the track and grows at most max_growth_px_s: blobs that merely touch
      // it do not make it take in the scene.
      const double dt = prediction_s(t, tr.last_update);
      const double grow = gate + parameters_.max_growth_px_s * dt;
      x0 = std::max(x0, tr.x_min + tr.vx * dt - grow);
      y0 = std::max(y0, tr.y_min + tr.vy * dt - grow);
      x1 = std::min(x1, tr.x_max + tr.vx * dt + grow);
      y1 = std::min(y1, tr.y_max + tr.vy * dt + grow);
      // (A blob may touch the gate's inclusive edge by less than a pixel.)
      x0 = std::min(x0, x1);
      y0 = std::min(y0, y1);
      tr.x_min = x0;
      tr.y_min = y0;
      tr.x_max = x1;
      tr.y_max = y1;
      tr.last_update = t;
      tr.last_support = t;
    }
    // The corner labels' votes: enough of them recently to confirm, one within hold_s to stay.
    const bool needs_votes = parameters_.confirm_flow_events > 0;
    const bool voted = !needs_votes || (static_cast<int>(tr.flow_labels.size()) >= parameters_.confirm_flow_events &&
                                        t - tr.flow_labels.front() <= flow_window_us_);
    const bool held = !needs_votes || (!tr.flow_labels.empty() && t - tr.flow_labels.back() <= hold_us_);
    const bool recent = t - tr.last_support <= gap_us_;
    if (tr.state == TrackState::confirmed && supported) {
      const bool first = !tr.seen;
      tr.seen = true;
      tr.seen_x_min = first ? tr.x_min : std::min(tr.seen_x_min, tr.x_min);
      tr.seen_y_min = first ? tr.y_min : std::min(tr.seen_y_min, tr.y_min);
      tr.seen_x_max = first ? tr.x_max : std::max(tr.seen_x_max, tr.x_max);
      tr.seen_y_max = first ? tr.y_max : std::max(tr.seen_y_max, tr.y_max);
    }
    switch (tr.state) {
      case TrackState::tentative:
        if (supported && t - tr.first_support >= confirm_us_ && voted) {
          tr.state = TrackState::confirmed;
          tr.was_confirmed = true;
          // Mostly where a confirmed track ended lately: the same object moving again, which
          // keeps its id (its tentative rows had another).
          if (const std::optional<Ended> e = reidentify(tr.x_min, tr.y_min, tr.x_max, tr.y_max)) {
            for (Blob& b : blobs_)
              if (b.track == tr.id) b.track = e->id;
            tr.id = e->id;
          }
        }
        break;
      case TrackState::confirmed:
        if (!recent || !held) {
          tr.state = TrackState::lost;
          tr.lost_since = t;
        }
        break;
      case TrackState::lost:
        if (supported && held) tr.state = TrackState::confirmed;
        break;
    }
  }
  merge_overlapping();
  // A blob labels events only within its track's box.
  for (Blob& b : blobs_) {
    const Track* tr = find(b.track);
    if (!tr) continue;
    b.x0 = std::max(b.x0, static_cast<int>(std::floor(tr->x_min)));
    b.y0 = std::max(b.y0, static_cast<int>(std::floor(tr->y_min)));
    b.x1 = std::min(b.x1, static_cast<int>(std::ceil(tr->x_max)));
    b.y1 = std::min(b.y1, static_cast<int>(std::ceil(tr->y_max)));
  }
  // Tentative tracks end at their first gap, lost ones once they have coasted long enough.
  // (A tentative track waiting for votes lives on while its support lasts.) One that was ever
  // confirmed is remembered, so that the object keeps its id when it moves again.
  std::erase_if(tracks_, [&](const Track& tr) {
    const std::int64_t unsupported = t - tr.last_support;
    if (tr.absorbed) return true;
    const bool ends = (tr.state == TrackState::tentative && unsupported > gap_us_) || (tr.state == TrackState::lost && t - tr.lost_since > coast_us_);
    if (ends && tr.was_confirmed) ended_.push_back({tr.id, tr.seen_x_min, tr.seen_y_min, tr.seen_x_max, tr.seen_y_max, t});
    return ends;
  });
  std::erase_if(ended_, [&](const Ended& e) { return t - e.t > reidentify_us_; });
  cell_claim_.assign(cell_blob_.size(), -1);
  const auto confirmed = [&](std::uint32_t id) {
    const Track* tr = find(id);
    return tr && tr->state == TrackState::confirmed;
  };
  for (std::size_t c = 0; c < cell_blob_.size(); ++c) {
    if (cell_blob_[c] < 0) continue;
    const std::uint32_t id = blobs_[static_cast<std::size_t>(cell_blob_[c])].track;
    if (confirmed(id)) cell_claim_[c] = cell_blob_[c];
  }
  if (parameters_.fill_boxes) {
    const int columns = static_cast<int>(cell_blob_.size()) / std::max(1, rows_);
    for (std::size_t i = 0; i < blobs_.size(); ++i) {
      const Blob& b = blobs_[i];
      if (!confirmed(b.track)) continue;
      for (int r = b.r_min; r <= b.r_max; ++r)
        for (int c = b.c_min; c <= b.c_max; ++c) {
          int& claim = cell_claim_[static_cast<std::size_t>(r * columns + c)];
          if (claim < 0) claim = static_cast<int>(i);
        }
    }
  }
}

std::optional<ObjectTracker::Ended> ObjectTracker::reidentify(double x0, double y0, double x1, double y1) {
  const double gate = parameters_.gate_px;
  double best = 0;
  std::size_t found = ended_.size();
  for (std::size_t i = 0; i < ended_.size(); ++i) {
    const Ended& e = ended_[i];
    const double o = overlap(x0, y0, x1, y1, e.x_min - gate, e.y_min - gate, e.x_max + gate, e.y_max + gate);
    // Most of the new blob where the old object was: a blob that merely crosses its box (another
    // object passing) starts a track of its own.
    if (o < 0.5 * (x1 - x0 + 1) * (y1 - y0 + 1)) continue;
    if (o > best) {
      best = o;
      found = i;
    }
  }
  // A lost track there is the same object too: it gives its id and goes.
  Track* lost = nullptr;
  for (Track& tr : tracks_) {
    if (tr.state != TrackState::lost || tr.absorbed) continue;
    const double o = overlap(x0, y0, x1, y1, tr.seen_x_min - gate, tr.seen_y_min - gate, tr.seen_x_max + gate, tr.seen_y_max + gate);
    if (o < 0.5 * (x1 - x0 + 1) * (y1 - y0 + 1) || o <= best) continue;
    best = o;
    lost = &tr;
  }
  if (lost) {
    lost->absorbed = true;
    return Ended{lost->id, lost->seen_x_min, lost->seen_y_min, lost->seen_x_max, lost->seen_y_max, lost->last_support};
  }
  if (found == ended_.size()) return std::nullopt;
  const Ended e = ended_[found];
  ended_.erase(ended_.begin() + static_cast<std::ptrdiff_t>(found));
  return e;
}

void ObjectTracker::merge_overlapping() {
  // Two tracks on one object (a blob that split and joined again, or a lost track and the new
  // one on its object): one goes into the other, which takes its box, votes and the better state.
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    for (std::size_t j = i + 1; j < tracks_.size(); ++j) {
      Track& a = tracks_[i];
      Track& b = tracks_[j];
      const double o = overlap(a.x_min, a.y_min, a.x_max, a.y_max, b.x_min, b.y_min, b.x_max, b.y_max);
      const double smaller = std::min((a.x_max - a.x_min + 1) * (a.y_max - a.y_min + 1), (b.x_max - b.x_min + 1) * (b.y_max - b.y_min + 1));
      if (o < 0.5 * smaller) continue;
      // The identity that was confirmed first stays (an object's lost track and the new one on it).
      const bool keep_a = a.was_confirmed != b.was_confirmed ? a.was_confirmed : a.first_support <= b.first_support;
      Track& kept = keep_a ? a : b;
      Track& gone = keep_a ? b : a;
      kept.x_min = std::min(kept.x_min, gone.x_min);
      kept.y_min = std::min(kept.y_min, gone.y_min);
      kept.x_max = std::max(kept.x_max, gone.x_max);
      kept.y_max = std::max(kept.y_max, gone.y_max);
      kept.last_support = std::max(kept.last_support, gone.last_support);
      if (gone.state == TrackState::confirmed) kept.state = TrackState::confirmed;
      kept.was_confirmed = kept.was_confirmed || gone.was_confirmed;
      if (gone.has_velocity) {
        kept.vx = gone.vx;
        kept.vy = gone.vy;
        kept.has_velocity = true;
      }
      kept.flow_labels.insert(kept.flow_labels.end(), gone.flow_labels.begin(), gone.flow_labels.end());
      std::sort(kept.flow_labels.begin(), kept.flow_labels.end());
      const auto keep = static_cast<std::size_t>(std::max(1, parameters_.confirm_flow_events));
      if (kept.flow_labels.size() > keep) kept.flow_labels.erase(kept.flow_labels.begin(), kept.flow_labels.end() - static_cast<std::ptrdiff_t>(keep));
      for (Blob& blob : blobs_)
        if (blob.track == gone.id) blob.track = kept.id;
      if (!keep_a) std::swap(a, b);  // the kept track stays at i
      tracks_.erase(tracks_.begin() + static_cast<std::ptrdiff_t>(j));
      j = i;  // compare the grown track with the rest again
    }
}

void ObjectTracker::count_event(std::uint32_t id, int x, int y) {
  Track* tr = find(id);
  if (!tr) return;
  if (tr->period_events == 0) {
    tr->px_min = tr->px_max = x;
    tr->py_min = tr->py_max = y;
  } else {
    tr->px_min = std::min(tr->px_min, x);
    tr->px_max = std::max(tr->px_max, x);
    tr->py_min = std::min(tr->py_min, y);
    tr->py_max = std::max(tr->py_max, y);
  }
  ++tr->period_events;
  tr->sum_x += x;
  tr->sum_y += y;
}

void ObjectTracker::report(std::int64_t t, std::vector<ObjectTrack>& out) {
  for (Track& tr : tracks_) {
    ObjectTrack row;
    row.t = t;
    row.id = tr.id;
    row.state = tr.state;
    row.vx = static_cast<float>(tr.vx);
    row.vy = static_cast<float>(tr.vy);
    row.events = tr.period_events;
    if (tr.period_events > 0) {
      row.x_min = tr.px_min;
      row.y_min = tr.py_min;
      row.x_max = tr.px_max;
      row.y_max = tr.py_max;
      row.cx = static_cast<float>(tr.sum_x / tr.period_events);
      row.cy = static_cast<float>(tr.sum_y / tr.period_events);
    } else {
      // No events of its own this period: where its motion has carried its last box.
      const double dt = prediction_s(t, tr.last_update);
      row.x_min = static_cast<int>(std::lround(tr.x_min + tr.vx * dt));
      row.y_min = static_cast<int>(std::lround(tr.y_min + tr.vy * dt));
      row.x_max = static_cast<int>(std::lround(tr.x_max + tr.vx * dt));
      row.y_max = static_cast<int>(std::lround(tr.y_max + tr.vy * dt));
      row.cx = static_cast<float>(tr.cx + tr.vx * dt);
      row.cy = static_cast<float>(tr.cy + tr.vy * dt);
    }
    // Confidence grows with how long the support has lasted (1 at three confirmation spans) and
    // falls as a lost track coasts.
    const double lasted = static_cast<double>(tr.last_support - tr.first_support) / static_cast<double>(std::max<std::int64_t>(1, 3 * confirm_us_));
    double confidence = std::min(1.0, lasted);
    if (tr.state == TrackState::lost)
      confidence *= std::max(0.0, 1.0 - static_cast<double>(t - tr.lost_since) / static_cast<double>(std::max<std::int64_t>(1, coast_us_)));
    row.confidence = static_cast<float>(std::clamp(confidence, 0.0, 1.0));  // rows trail the tracks by the label delay
    out.push_back(row);
    tr.period_events = 0;
    tr.sum_x = tr.sum_y = 0;
  }
}

}  // namespace imd
