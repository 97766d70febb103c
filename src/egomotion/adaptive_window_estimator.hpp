#pragma once
// Velocity from sampled positions by adaptive windowing with least-squares fits (Janabi-Sharifi
// et al. 2000; the iCub's AWLinEstimator and AWQuadEstimator): for each new sample, the longest
// window (up to max_window samples) whose least-squares fit stays within noise_bound of every
// sample in it gives the velocity at the newest sample. Short windows when the signal turns,
// long ones when it is smooth: far less noise than a finite difference.
//
// order 1 fits a line (first-order adaptive windowing): its slope is the velocity at the
// window's middle, so it lags when the signal accelerates. order 2 fits a parabola and takes
// its derivative at the newest sample: no lag for constant acceleration, and measured better
// than both a finite difference and order 1 on head-like motions (tests/egomotion).

#include <cstdint>
#include <deque>
#include <vector>

namespace imd {

// The encoder velocity estimator's parameters (after Janabi-Sharifi et al. 2000).
struct AdaptiveWindowParameters {
  int max_window = 20;        // samples
  double noise_bound = 0.02;  // in position units: the encoders' quantisation plus noise
  int order = 2;              // 1: a line per window, 2: a parabola

  void validate() const;  // throws std::invalid_argument naming the impossible value
};

// Velocities from encoder positions: per channel, the longest window of recent samples whose fit
// stays within the noise bound of every sample in it, and that fit's slope at the newest.
class AdaptiveWindowEstimator {
 public:
  // For `channels` joints; throws std::invalid_argument for impossible parameters.
  AdaptiveWindowEstimator(int channels, const AdaptiveWindowParameters& parameters);
  // The velocity of every channel (position units per second) after this sample; zero until
  // two samples have been seen. Times must increase.
  const std::vector<double>& add(std::int64_t t_us, const std::vector<double>& position);
  // The window each channel used for the last velocity (samples, 1 before two samples).
  const std::vector<int>& windows() const { return windows_; }

 private:
  AdaptiveWindowParameters parameters_;
  std::deque<std::int64_t> times_;
  std::vector<std::deque<double>> history_;  // per channel, newest last
  std::vector<double> velocity_;
  std::vector<int> windows_;
};

}  // namespace imd
