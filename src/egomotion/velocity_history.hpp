#pragma once
// The robot's recent velocity as a step function (each sample holds until the next) and its
// average over a span of time, exactly: the integral over [t0, t1] divided by t1 − t0. A flow
// event's velocity is a line fitted over such a span, so the prediction it is compared with
// (and the training input it is paired with) is the velocity averaged over the same span.
// Bounded: samples older than the horizon behind the newest are dropped.

#include <cstdint>
#include <deque>
#include <vector>

#include "egomotion/velocity_source.hpp"

namespace imd {

// The robot's velocity over the recent past, a step function of its samples, so that a
// prediction can use the velocity averaged over a flow event's fit span.
class VelocityHistory {
 public:
  // Keeps the samples of the last horizon_s seconds (before the newest).
  explicit VelocityHistory(double horizon_s = 2.0);
  // Samples in time order; one at the newest sample's time replaces it.
  void push(const VelocitySample& s);
  bool empty() const { return samples_.empty(); }          // no sample yet
  std::size_t size() const { return samples_.size(); }     // samples kept
  // The mean velocity over [t0, t1] (t0 <= t1). Before the first sample the first holds; a
  // span of zero length (or one wholly after the newest sample) gives the sample in effect.
  // Spans reaching behind the horizon see the oldest sample kept. Requires !empty().
  std::vector<double> average(std::int64_t t0_us, std::int64_t t1_us) const;
  // The sample in effect at t (the newest at or before t; the first before any).
  const std::vector<double>& at(std::int64_t t_us) const;

 private:
  std::size_t index_at(std::int64_t t_us) const;
  std::int64_t horizon_us_;
  // Each sample with the integral of all samples before it from the oldest's time, so that an
  // average is two look-ups.
  struct Entry {
    std::int64_t t;
    std::vector<double> v, integral;  // integral: Σ v·duration (°/s·µs) from the oldest sample's time to t
  };
  std::deque<Entry> samples_;
  std::vector<double> integral_at(std::int64_t t_us) const;
};

}  // namespace imd
