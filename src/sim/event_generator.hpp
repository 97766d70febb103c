#pragma once
// Pixels of an event camera driven by a sequence of log-intensity frames: each pixel remembers
// the log intensity of its last event and fires when the present one has moved a contrast
// threshold away (ON up, OFF down), as many times as it crossed; crossing times are interpolated
// linearly between frames. Thresholds differ from pixel to pixel (mismatch); a pixel is blind for
// a refractory period after it fires; background activity adds random events; hot pixels fire
// at high random rates; a flickering lamp modulates a rectangle of pixels' intensity.

#include <cstdint>
#include <random>
#include <vector>

namespace imd::sim {

// A rectangle of pixels lit by a lamp on mains power: their intensity is multiplied by
// 1 + depth·cos(2π·frequency·t), so each fires ON and OFF bursts at that frequency.
struct FlickerParameters {
  double frequency_hz = 100;  // the lamp's flicker (twice the mains frequency)
  double depth = 0;           // modulation depth in [0, 1): 0 no flicker
  int x = 0, y = 0;           // the rectangle's top-left pixel
  int width = 0, height = 0;  // its size in pixels (0: no flicker)
  bool active() const { return depth > 0 && width > 0 && height > 0; }
};

struct PixelParameters {
  double contrast_on = 0.20;        // log-intensity step of an ON event
  double contrast_off = 0.20;       // and of an OFF event
  double contrast_sigma = 0.02;     // per-pixel mismatch (standard deviation of the thresholds)
  double refractory_us = 100.0;     // a pixel ignores crossings this soon after it fired
  double noise_rate_hz = 0.1;       // background activity, per pixel
  double hot_pixel_fraction = 0;    // share of pixels that are hot
  double hot_rate_min_hz = 100;     // each hot pixel fires at a rate drawn uniformly in [min, max],
  double hot_rate_max_hz = 1000;    // random polarity, whatever it sees
  FlickerParameters flicker;        // a flickering lamp's rectangle
};

// What made an event: the scene's intensity (through the pixel's threshold), background
// activity, a hot pixel, or a pixel of the flickering rectangle (whatever it sees). Only the
// scene's events can be a moving object's.
enum class EventSource : std::uint8_t { scene, noise, hot_pixel, flicker };

struct PixelEvent {
  double t_us;
  std::int32_t pixel;  // y * width + x
  std::uint8_t p;      // 1 ON
  EventSource source;
};

struct HotPixel {
  std::int32_t pixel;  // y * width + x
  double rate_hz;      // its mean event rate
};

class EventGenerator {
 public:
  EventGenerator(int width, int height, const PixelParameters& parameters, std::uint64_t seed);
  // The first frame: sets every pixel's reference, emits nothing.
  void start(const std::vector<float>& log_intensity);
  // Pixels see log intensity go linearly from the previous frame (at t0) to `log_intensity` (at
  // t1); appends their events and the background noise of [t0, t1) to `out`, sorted by time.
  void step(const std::vector<float>& log_intensity, double t0_us, double t1_us, std::vector<PixelEvent>& out);

  const std::vector<HotPixel>& hot_pixels() const { return hot_; }  // in pixel order

 private:
  // The lamp's log-intensity factor at t.
  double flicker_log(double t_us) const;
  bool in_flicker(std::size_t pixel) const;

  int width_, height_;
  PixelParameters parameters_;
  std::mt19937_64 rng_;
  std::vector<float> previous_;
  std::vector<double> reference_;
  std::vector<float> contrast_on_, contrast_off_;
  std::vector<double> last_event_us_;
  std::vector<HotPixel> hot_;
  double hot_rate_sum_ = 0;
  std::mt19937_64 hot_rng_;  // hot pixels' own draws, so the others' stay as they are without them
};

}  // namespace imd::sim
