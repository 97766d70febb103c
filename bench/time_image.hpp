#pragma once
// The field's usual dense baseline, a peer of imd's corner pipeline: the ego-motion-compensated
// time image (Mitrokhin et al., IROS 2018, "Event-based moving object detection and tracking",
// with the ego-motion taken from a model of the robot's velocity, as the IMU-based works do).
//
// Events are labelled a window (10 ms) at a time, each from the time image of the span of time
// centred on it (the span at least the window; the two equal, each window's image is its own).
// For a span [t0, t0 + span) of events and the ego-motion flow field the model predicts for the
// robot's velocity over that span, each event is warped back to t0,
//   x' = x − v(x, y)·(t − t0),
// and the warped image accumulates per pixel the event count and the mean of (t − t0) / span
// (the time image T, in [0, 1)). Where the model explains the motion, an edge's events fall on
// one line of pixels throughout the span and their mean time is near the local one; where
// something moves otherwise its events stay smeared along its own motion, so its mean time
// ramps along the smear. A pixel is a candidate where
//   ρ = T(x) − (mean of T over the (2r+1)² neighbourhood without x, weighted by the counts)
// passes ±threshold (pixels with fewer than min_count events take no part). The candidates,
// joined by a dilation, form 8-connected blobs; the largest (at most max_blobs, each with at
// least min_blob candidate pixels) are kept, and every event whose warped pixel falls in a kept
// blob is labelled independent. The object must move a few pixels against the background within
// the span for its events to smear: a span of several windows is what lets slow motion show.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "egomotion/flow_field.hpp"
#include "events/event.hpp"
#include "events/sensor_geometry.hpp"

namespace imd::bench {

// The baseline's parameters (the command line's options of the same names).
struct TimeImageParameters {
  // The defaults were chosen on simulated recordings of seed 201 (docs/benchmarks.md).
  std::int64_t window_us = 10'000;  // events are labelled this many µs at a time
  std::int64_t span_us = 120'000;   // from the time image of this many µs centred on them (>= window_us)
  double threshold = 0.28;          // |ρ| a candidate pixel reaches, in spans
  int radius = 7;                   // r: the neighbourhood is (2r+1)² pixels
  int min_count = 3;                // events a pixel needs to take part
  int dilate = 4;                   // candidates closer than this many pixels join one blob (and the blob covers them)
  int min_blob = 150;               // candidate pixels a kept blob has at least
  int max_blobs = 1;                // blobs kept per image, the largest first

  // Throws std::invalid_argument naming the impossible value.
  void validate() const {
    if (window_us <= 0) throw std::invalid_argument("--window must be positive");
    if (span_us < window_us) throw std::invalid_argument("--span must be at least --window");
    if (!(threshold > 0) || !std::isfinite(threshold)) throw std::invalid_argument("--threshold must be a positive number");
    if (radius < 1 || radius > 50) throw std::invalid_argument("--radius must be in [1, 50]");
    if (min_count < 1) throw std::invalid_argument("--min-count must be at least 1");
    if (dilate < 0 || dilate > 50) throw std::invalid_argument("--dilate must be in [0, 50]");
    if (min_blob < 1) throw std::invalid_argument("--min-blob must be at least 1");
    if (max_blobs < 1) throw std::invalid_argument("--max-blobs must be at least 1");
  }
};

// Builds one time image at a time and labels its events; keeps its images between calls (no allocation
// after the first).
class TimeImageSegmenter {
 public:
  TimeImageSegmenter(SensorGeometry geometry, const TimeImageParameters& p)
      : w_(static_cast<int>(geometry.width)), h_(static_cast<int>(geometry.height)), p_(p) {
    p_.validate();
    const auto n = static_cast<std::size_t>(w_) * static_cast<std::size_t>(h_);
    count_.assign(n, 0);
    sum_.assign(n, 0);
    candidate_.assign(n, 0);
    mask_.assign(n, 0);
    component_.assign(n, 0);
    const auto ni = static_cast<std::size_t>(w_ + 1) * static_cast<std::size_t>(h_ + 1);
    integral_count_.assign(ni, 0);
    integral_sum_.assign(ni, 0);
    integral_candidate_.assign(ni, 0);
  }

  // The time image of `events` (all within [t0, t0 + span), in time order) warped by `field`,
  // the ego-motion flow (px/s) for the span, and its kept blobs; then label(i) tells event i's.
  void build(std::span<const Event> events, std::int64_t t0, const FlowField& field) {
    std::fill(count_.begin(), count_.end(), 0);
    std::fill(sum_.begin(), sum_.end(), 0.0);
    warped_.resize(events.size());
    const double span_s = static_cast<double>(p_.span_us) * 1e-6;
    for (std::size_t i = 0; i < events.size(); ++i) {
      const Event& e = events[i];
      const double dt = static_cast<double>(e.t - t0) * 1e-6;
      const FlowPrediction f = field.at(e.x, e.y);
      const auto x = static_cast<int>(std::floor(e.x - f.mu_vx * dt + 0.5));
      const auto y = static_cast<int>(std::floor(e.y - f.mu_vy * dt + 0.5));
      if (x < 0 || y < 0 || x >= w_ || y >= h_) {
        warped_[i] = -1;
        continue;
      }
      const int k = y * w_ + x;
      warped_[i] = k;
      count_[static_cast<std::size_t>(k)] += 1;
      sum_[static_cast<std::size_t>(k)] += std::clamp(dt / span_s, 0.0, 1.0);
    }
    find_candidates();
    keep_blobs();
    images_ += 1;
    images_with_blob_ += kept_blobs_ > 0;
  }
  // 1 where the last build()'s event i is independent motion (its warped pixel in a kept blob), else 0.
  std::uint8_t label(std::size_t i) const { return warped_[i] >= 0 && mask_[static_cast<std::size_t>(warped_[i])] == 2 ? 1 : 0; }
  // Every event of one span labelled from its own image: labels[i] for events[i].
  void label_all(std::span<const Event> events, std::int64_t t0, const FlowField& field, std::span<std::uint8_t> labels) {
    if (labels.size() != events.size()) throw std::invalid_argument("time image: one label per event");
    build(events, t0, field);
    for (std::size_t i = 0; i < events.size(); ++i) labels[i] = label(i);
  }

  std::uint64_t images() const { return images_; }                        // time images built so far
  std::uint64_t images_with_blob() const { return images_with_blob_; }    // of which kept a blob
  int last_candidates() const { return candidates_; }                        // the last image's candidate pixels
  int last_blobs() const { return kept_blobs_; }                             // the last image's kept blobs

 private:
  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x); }
  std::size_t at_integral(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w_ + 1) + static_cast<std::size_t>(x);
  }
  template <typename T>
  static T box(const std::vector<T>& integral, std::size_t stride, int x0, int y0, int x1, int y1) {  // [x0, x1) × [y0, y1)
    const auto s = [&](int x, int y) { return integral[static_cast<std::size_t>(y) * stride + static_cast<std::size_t>(x)]; };
    return s(x1, y1) - s(x0, y1) - s(x1, y0) + s(x0, y0);
  }
  template <typename T, typename Value>
  void integrate(std::vector<T>& integral, Value value) const {
    for (int y = 0; y < h_; ++y) {
      T row = 0;
      for (int x = 0; x < w_; ++x) {
        row += value(at(x, y));
        integral[at_integral(x + 1, y + 1)] = integral[at_integral(x + 1, y)] + row;
      }
    }
  }

  // candidate_[k] = 1 where |ρ| >= threshold.
  void find_candidates() {
    const auto taking = [&](std::size_t k) { return count_[k] >= static_cast<std::uint32_t>(p_.min_count); };
    integrate(integral_count_, [&](std::size_t k) { return taking(k) ? static_cast<double>(count_[k]) : 0.0; });
    integrate(integral_sum_, [&](std::size_t k) { return taking(k) ? sum_[k] : 0.0; });
    const std::size_t stride = static_cast<std::size_t>(w_ + 1);
    candidates_ = 0;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        const std::size_t k = at(x, y);
        candidate_[k] = 0;
        if (!taking(k)) continue;
        const int x0 = std::max(0, x - p_.radius), x1 = std::min(w_, x + p_.radius + 1);
        const int y0 = std::max(0, y - p_.radius), y1 = std::min(h_, y + p_.radius + 1);
        const double c = box(integral_count_, stride, x0, y0, x1, y1) - count_[k];
        if (c <= 0) continue;
        const double local = (box(integral_sum_, stride, x0, y0, x1, y1) - sum_[k]) / c;
        const double rho = sum_[k] / count_[k] - local;
        if (std::abs(rho) >= p_.threshold) {
          candidate_[k] = 1;
          ++candidates_;
        }
      }
  }

  // mask_[k] = 2 inside a kept blob (the dilated candidates of its component), else 0 or 1.
  void keep_blobs() {
    kept_blobs_ = 0;
    std::fill(mask_.begin(), mask_.end(), 0);
    if (candidates_ < p_.min_blob) return;
    // The dilation: a pixel is in the mask where a candidate lies within `dilate` (Chebyshev).
    integrate(integral_candidate_, [&](std::size_t k) { return static_cast<int>(candidate_[k]); });
    const std::size_t stride = static_cast<std::size_t>(w_ + 1);
    const int d = p_.dilate;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x)
        mask_[at(x, y)] = box(integral_candidate_, stride, std::max(0, x - d), std::max(0, y - d), std::min(w_, x + d + 1),
                              std::min(h_, y + d + 1)) > 0;
    // 8-connected components of the mask, each with its candidate pixels.
    std::fill(component_.begin(), component_.end(), 0);
    blobs_.clear();
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) {
        if (!mask_[at(x, y)] || component_[at(x, y)]) continue;
        const int id = static_cast<int>(blobs_.size()) + 1;
        Blob b{id, 0};
        stack_.clear();
        stack_.push_back(static_cast<int>(at(x, y)));
        component_[at(x, y)] = id;
        while (!stack_.empty()) {
          const int k = stack_.back();
          stack_.pop_back();
          b.candidates += candidate_[static_cast<std::size_t>(k)];
          const int kx = k % w_, ky = k / w_;
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const int nx = kx + dx, ny = ky + dy;
              if (nx < 0 || ny < 0 || nx >= w_ || ny >= h_) continue;
              const std::size_t n = at(nx, ny);
              if (!mask_[n] || component_[n]) continue;
              component_[n] = id;
              stack_.push_back(static_cast<int>(n));
            }
        }
        blobs_.push_back(b);
      }
    std::sort(blobs_.begin(), blobs_.end(), [](const Blob& a, const Blob& b) { return a.candidates > b.candidates; });
    keep_.assign(blobs_.size() + 1, 0);
    for (const Blob& b : blobs_) {
      if (kept_blobs_ >= p_.max_blobs || b.candidates < p_.min_blob) break;
      keep_[static_cast<std::size_t>(b.id)] = 1;
      ++kept_blobs_;
    }
    if (kept_blobs_ == 0) return;
    for (std::size_t k = 0; k < mask_.size(); ++k)
      if (mask_[k] && keep_[static_cast<std::size_t>(component_[k])]) mask_[k] = 2;
  }

  struct Blob {
    int id;
    int candidates;
  };
  int w_, h_;
  TimeImageParameters p_;
  std::vector<std::uint32_t> count_;
  std::vector<double> sum_;
  std::vector<std::uint8_t> candidate_, mask_, keep_;
  std::vector<int> component_, stack_, warped_;
  std::vector<double> integral_count_, integral_sum_;
  std::vector<int> integral_candidate_;
  std::vector<Blob> blobs_;
  int candidates_ = 0, kept_blobs_ = 0;
  std::uint64_t images_ = 0, images_with_blob_ = 0;
};

}  // namespace imd::bench
