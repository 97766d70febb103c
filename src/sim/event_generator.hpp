#pragma once
// Pixels of an event camera driven by a sequence of log-intensity frames: each pixel remembers
// the log intensity of its last event and fires when the present one has moved a contrast
// threshold away (ON up, OFF down), as many times as it crossed; crossing times are interpolated
// linearly between frames. Thresholds differ from pixel to pixel (mismatch); a pixel is blind for
// a refractory period after it fires; background activity adds random events.

#include <cstdint>
#include <random>
#include <vector>

namespace imd::sim {

struct PixelParameters {
  double contrast_on = 0.20;        // log-intensity step of an ON event
  double contrast_off = 0.20;       // and of an OFF event
  double contrast_sigma = 0.02;     // per-pixel mismatch (standard deviation of the thresholds)
  double refractory_us = 100.0;     // a pixel ignores crossings this soon after it fired
  double noise_rate_hz = 0.1;       // background activity, per pixel
};

struct PixelEvent {
  double t_us;
  std::int32_t pixel;  // y * width + x
  std::uint8_t p;      // 1 ON
  bool noise;
};

class EventGenerator {
 public:
  EventGenerator(int width, int height, const PixelParameters& parameters, std::uint64_t seed);
  // The first frame: sets every pixel's reference, emits nothing.
  void start(const std::vector<float>& log_intensity);
  // Pixels see log intensity go linearly from the previous frame (at t0) to `log_intensity` (at
  // t1); appends their events and the background noise of [t0, t1) to `out`, sorted by time.
  void step(const std::vector<float>& log_intensity, double t0_us, double t1_us, std::vector<PixelEvent>& out);

 private:
  int width_, height_;
  PixelParameters parameters_;
  std::mt19937_64 rng_;
  std::vector<float> previous_;
  std::vector<double> reference_;
  std::vector<float> contrast_on_, contrast_off_;
  std::vector<double> last_event_us_;
};

}  // namespace imd::sim
