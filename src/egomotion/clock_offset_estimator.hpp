#pragma once
// The offset between a motion log's clock and the events' clock, from the data. The event rate
// of a camera turning over a static scene grows with its image speed at no delay (an event is
// the moment a pixel sees the change), so the events per bin and the log's speed (the norm of
// its velocities) in the same bins are alike up to a scale and the clock offset: the offset
// whose normalised cross-correlation of the two is highest wins. The peak is refined to a
// fraction of a bin by a parabola through it and its two neighbours. Its uncertainty is a
// delete-a-block jackknife (the recording cut into blocks, the offset found again without each
// block in turn): the rate also follows the scene's texture passing by, which biases the peak
// by a different amount in each stretch of motion, and how much the answer depends on which
// stretches one has is what the jackknife measures, with no model of the noise.
// The log's velocities must not lag (encoders differentiated by central differences, not the
// causal estimator): a lag reads as clock offset.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "egomotion/velocity_source.hpp"
#include "events/event.hpp"

namespace imd {

// How the offset is searched for.
struct ClockOffsetOptions {
  std::int64_t bin_us = 2000;        // the curves' time step
  std::int64_t search_us = 500000;   // offsets tried: within ±this
  // A centred moving average this long taken from the rate and the log's speed (0: none): a
  // trend the whole recording long (a turn slowing throughout) correlates at every offset.
  std::int64_t highpass_us = 0;
  int blocks = 8;                    // the jackknife's blocks
  // Below this peak correlation the curves are too unlike for the peak to mean an offset.
  double min_correlation = 0.3;
  // A second peak, outside the main one's lobe, this close to it (as a fraction of its height)
  // makes the answer ambiguous.
  double max_second_peak = 0.9;
  // The log's speed must vary by at least this much (standard deviation of its bins, in its
  // units: °/s) for there to be motion to align with.
  double min_speed_variation = 0.5;
  // A jackknife spread beyond this (µs) means the peak depends on which stretch of the recording
  // one has: no answer.
  double max_uncertainty_us = 20000;
  // Throws std::invalid_argument naming the first impossible value.
  void validate() const;
};

// What the search found. offset_us is d in: motion-log time + d = event time.
struct ClockOffset {
  double offset_us = 0;          // the estimate (µs)
  double uncertainty_us = 0;     // one standard deviation: the jackknife's
  double peak_correlation = 0;   // the correlation at the peak
  double second_peak = 0;        // the highest correlation outside the main peak's lobe (0: none)
  double searched_us = 0;        // the widest offset tried (the search window, less where the curves' overlap would be short)
  std::vector<double> block_offsets_us;  // the jackknife's estimates, one per block left out
  std::vector<double> lags_us;           // every offset tried
  std::vector<double> correlation;       // the correlation at each (NaN where the overlap is too short)
  double log_speed_variation = 0;  // standard deviation of the log's binned speed
  std::uint64_t events = 0;        // events seen
  // Empty when the estimate holds; else why it does not (no motion, a weak, ambiguous or
  // unstable peak, a peak at the window's edge), in words for a user.
  std::string refusal;
};

// Accumulates a recording's events, then aligns a motion log with them.
class ClockOffsetEstimator {
 public:
  // Throws std::invalid_argument for impossible options.
  explicit ClockOffsetEstimator(const ClockOffsetOptions& options);
  // Events in time order, any number of calls.
  void add_events(EventSpan events);
  // The offset of `log` (its samples on its own clock, in time order) against the events seen.
  ClockOffset estimate(const std::vector<VelocitySample>& log) const;

 private:
  ClockOffsetOptions options_;
  bool started_ = false;
  std::int64_t t0_ = 0;                 // the first event's bin starts here
  std::vector<double> rate_;            // events per bin
  std::uint64_t events_ = 0;
};

}  // namespace imd
