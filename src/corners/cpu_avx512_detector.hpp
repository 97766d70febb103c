#pragma once
// The corner stage on AVX-512 (x86-64 with F, BW and VL), with exactly the reference's scores.
//
// A window row is one 16-lane register of 32-bit ages (events since the pixel fired). The q-th
// smallest age is found by counting lanes against a threshold, starting from the threshold this
// pixel used last time (the window has barely changed since) and correcting it one age at a time,
// or by bisection when it is far off. The patch rows are the comparison masks themselves, and the
// separable Sobel sums of a row come from one table look-up indexed by the row's bits.
//
// 32-bit ages are exact for pixels that fired fewer than 2·refresh_period events ago ("fresh");
// every refresh_period events older ones are clamped so they never wrap. A window whose patch
// would need the order among clamped pixels is decided on the 64-bit sequence numbers instead.

#include <array>
#include <cstdint>
#include <vector>

#include "corners/cpu_corner_detector.hpp"
#include "corners/harris_parameters.hpp"
#include "events/sensor_geometry.hpp"

namespace imd {

class CpuAvx512Detector : public CpuCornerDetector {
 public:
  // How each event's patch was found: counts for tests and benchmarks.
  struct Statistics {
    std::uint64_t guess_exact = 0;     // the pixel's last threshold still held q pixels
    std::uint64_t guess_stepped = 0;   // corrected a few ages at a time
    std::uint64_t searched = 0;        // the guess was far off: interpolated, bisected
    std::uint64_t all_fresh = 0;       // at most q pixels fired: all of them
    std::uint64_t exact_fallback = 0;  // decided on 64-bit sequence numbers
  };

  // Whether this CPU has the instructions and the parameters fit: a window row in 16 lanes
  // (l <= 5 with Sobel 5, l <= 4 with Sobel 3) and a Sobel response row in 8.
  static bool supported(const HarrisParameters& parameters);

  CpuAvx512Detector(SensorGeometry geometry, const HarrisParameters& parameters, std::uint32_t refresh_period = 1u << 30);
  void process(EventSpan events, std::vector<CornerEvent>& out) override;
  void score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) override;
  void import_surface(const std::uint64_t* numbers, std::uint64_t applied) override;
  const Statistics& statistics() const { return statistics_; }

 protected:
  Surface surface() const override;

 private:
  // Built for AVX-512 whatever the rest is built for; called only where supported(). Without
  // `scored`, writes every event's CornerEvent to `corners`; with it, the chosen events' scores
  // to `scores`. Returns the index of the first event outside the sensor (and stops there), or
  // the span's size.
  template <int side, int n>
  __attribute__((target("avx512f,avx512bw,avx512vl,avx2,popcnt"))) std::size_t run(EventSpan events, const std::uint8_t* scored,
                                                                                   CornerEvent* corners, std::int64_t* scores);
  template <int side, int n>
  __attribute__((target("avx512f,avx512bw,avx512vl,avx2,popcnt"))) std::int64_t score(const std::uint32_t* rows) const;
  void clamp_old_ages(std::uint32_t now);

  std::size_t (CpuAvx512Detector::*run_)(EventSpan, const std::uint8_t*, CornerEvent*, std::int64_t*) = nullptr;

  SensorGeometry geometry_;
  HarrisParameters parameters_;
  HarrisTables tables_;
  std::uint32_t refresh_period_;
  std::size_t stride_, plane_;                 // the padded age surface: l pixels of margin all round
  std::vector<std::uint32_t> stamps_;          // low 32 bits of each pixel's sequence number (padded)
  std::vector<std::uint32_t> thresholds_;      // per pixel: the oldest stamp in its last patch
  std::vector<std::uint64_t> sequence_numbers_;  // the exact surface, for the fallback
  std::vector<std::uint64_t> scratch_;
  std::uint64_t sequence_ = 0;
  bool clamped_any_ = false;
  std::vector<std::array<std::int8_t, 16>> row_sums_;  // per row bit mask: 8 smoothing, 8 derivative sums
  std::array<std::array<std::int16_t, 16>, 8> vertical_taps_{};  // per Sobel tap: derivative | smoothing
  std::array<std::array<std::int16_t, 16>, 8> weights_{};        // per response row, in both halves
  Statistics statistics_;
};

}  // namespace imd
