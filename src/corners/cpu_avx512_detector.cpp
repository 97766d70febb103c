#include "corners/cpu_avx512_detector.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <stdexcept>

#include "corners/window_selection.hpp"

// Only the functions marked IMD_AVX512 use AVX-512; the rest of the file is built for the
// baseline target, so the class can be linked everywhere and is made only where supported().
#define IMD_AVX512 __attribute__((target("avx512f,avx512bw,avx512vl,avx2,popcnt")))

// GCC 12's AVX-512 intrinsics fill don't-care operands with a deliberately self-initialised
// "undefined" register, which its own -Wmaybe-uninitialized then reports at every use.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace imd {

namespace {

constexpr std::uint32_t kStepLimit = 6;  // ages off the answer that are stepped over one at a time
constexpr int kInterpolationRounds = 4;    // before the search falls back to bisection

// The largest and the smallest lane of a register.
IMD_AVX512 inline std::uint32_t max_lane(__m512i v) {
  v = _mm512_max_epu32(v, _mm512_shuffle_i64x2(v, v, 0x4e));
  v = _mm512_max_epu32(v, _mm512_shuffle_i64x2(v, v, 0xb1));
  v = _mm512_max_epu32(v, _mm512_shuffle_epi32(v, _MM_PERM_BADC));
  v = _mm512_max_epu32(v, _mm512_shuffle_epi32(v, _MM_PERM_CDAB));
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm512_castsi512_si128(v)));
}

IMD_AVX512 inline std::uint32_t min_lane(__m512i v) {
  v = _mm512_min_epu32(v, _mm512_shuffle_i64x2(v, v, 0x4e));
  v = _mm512_min_epu32(v, _mm512_shuffle_i64x2(v, v, 0xb1));
  v = _mm512_min_epu32(v, _mm512_shuffle_epi32(v, _MM_PERM_BADC));
  v = _mm512_min_epu32(v, _mm512_shuffle_epi32(v, _MM_PERM_CDAB));
  return static_cast<std::uint32_t>(_mm_cvtsi128_si32(_mm512_castsi512_si128(v)));
}

// The oldest age at most `limit`, and the newest age beyond it, over the window's rows (two
// accumulators halve the dependency chain).
template <int side>
IMD_AVX512 inline std::uint32_t oldest_within(const __m512i* ages, std::uint32_t limit) {
  const __m512i l = _mm512_set1_epi32(static_cast<int>(limit));
  __m512i a = _mm512_setzero_si512(), b = _mm512_setzero_si512();
  int r = 0;
  for (; r + 1 < side; r += 2) {
    a = _mm512_mask_max_epu32(a, _mm512_cmple_epu32_mask(ages[r], l), a, ages[r]);
    b = _mm512_mask_max_epu32(b, _mm512_cmple_epu32_mask(ages[r + 1], l), b, ages[r + 1]);
  }
  if (r < side) a = _mm512_mask_max_epu32(a, _mm512_cmple_epu32_mask(ages[r], l), a, ages[r]);
  return max_lane(_mm512_max_epu32(a, b));
}

template <int side>
IMD_AVX512 inline std::uint32_t newest_beyond(const __m512i* ages, std::uint32_t limit) {
  const __m512i l = _mm512_set1_epi32(static_cast<int>(limit));
  __m512i a = _mm512_set1_epi32(-1), b = a;
  int r = 0;
  for (; r + 1 < side; r += 2) {
    a = _mm512_mask_min_epu32(a, _mm512_cmpgt_epu32_mask(ages[r], l), a, ages[r]);
    b = _mm512_mask_min_epu32(b, _mm512_cmpgt_epu32_mask(ages[r + 1], l), b, ages[r + 1]);
  }
  if (r < side) a = _mm512_mask_min_epu32(a, _mm512_cmpgt_epu32_mask(ages[r], l), a, ages[r]);
  return min_lane(_mm512_min_epu32(a, b));
}

// How many of the window's pixels are at most `age` events old.
template <int side>
IMD_AVX512 inline std::uint32_t count_within(const __m512i* ages, std::uint32_t age) {
  const __m512i a = _mm512_set1_epi32(static_cast<int>(age));
  std::uint32_t n = 0;
  for (int r = 0; r < side; ++r) n += static_cast<std::uint32_t>(std::popcount(static_cast<unsigned>(_mm512_cmple_epu32_mask(ages[r], a))));
  return n;
}

}  // namespace

bool CpuAvx512Detector::supported(const HarrisParameters& p) {
  __builtin_cpu_init();
  const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("popcnt");
  return cpu && p.window_side() <= 11 && p.response_side() <= 8;
}

CpuAvx512Detector::CpuAvx512Detector(SensorGeometry geometry, const HarrisParameters& parameters, std::uint32_t refresh_period)
    : geometry_(geometry), parameters_(parameters), tables_(HarrisTables::from(parameters)), refresh_period_(refresh_period) {
  if (!geometry.valid()) throw std::invalid_argument("impossible sensor size " + geometry.to_string());
  if (!supported(parameters)) throw std::invalid_argument("the AVX-512 corner path does not run these parameters on this CPU");
  // Ages stay below 3·period between clamps, so they never wrap in 32 bits.
  if (refresh_period < 1 || refresh_period > (1u << 30)) throw std::invalid_argument("refresh period must be within 1..2^30");
  const int l = parameters.radius, n = tables_.sobel_size, m = tables_.response_side, side = tables_.window_side;
  const std::size_t planes = parameters.split_polarity ? 2 : 1;
  stride_ = geometry.width + 2 * static_cast<std::size_t>(l);
  plane_ = stride_ * (geometry.height + 2 * static_cast<std::size_t>(l));
  // Never-fired pixels and the margin start as old as a clamped pixel: never fresh.
  // (16 words of slack: a row load spans 16 lanes, the window's and the masked-off rest.)
  stamps_.assign(plane_ * planes + 16, 0u - 2 * refresh_period);
  thresholds_.assign(stamps_.size(), 0);
  sequence_numbers_.assign(static_cast<std::size_t>(geometry.width) * geometry.height * planes, 0);
  scratch_.reserve(static_cast<std::size_t>(side * side));
  // kernel_x = smooth (down the rows) x derivative (across); kernel_x[0][b] = d[b], kernel_y[0][b] = s[b].
  std::array<std::int32_t, 8> smooth{}, derivative{};
  for (int b = 0; b < n; ++b) {
    derivative[static_cast<std::size_t>(b)] = tables_.kernel_x[static_cast<std::size_t>(b)];
    smooth[static_cast<std::size_t>(b)] = tables_.kernel_y[static_cast<std::size_t>(b)];
  }
  row_sums_.assign(std::size_t{1} << side, {});
  for (std::uint32_t bits = 0; bits < (1u << side); ++bits)
    for (int c = 0; c < m; ++c) {
      int s = 0, d = 0;
      for (int b = 0; b < n; ++b)
        if (bits & (1u << (c + b))) {
          s += smooth[static_cast<std::size_t>(b)];
          d += derivative[static_cast<std::size_t>(b)];
        }
      row_sums_[bits][static_cast<std::size_t>(c)] = static_cast<std::int8_t>(s);
      row_sums_[bits][static_cast<std::size_t>(8 + c)] = static_cast<std::int8_t>(d);
    }
  // Lanes 0..7 take the vertical derivative of the smoothing sums (gy), lanes 8..15 the vertical
  // smoothing of the derivative sums (gx).
  for (int a = 0; a < n; ++a)
    for (int c = 0; c < 8; ++c) {
      vertical_taps_[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)] = static_cast<std::int16_t>(derivative[static_cast<std::size_t>(a)]);
      vertical_taps_[static_cast<std::size_t>(a)][static_cast<std::size_t>(8 + c)] = static_cast<std::int16_t>(smooth[static_cast<std::size_t>(a)]);
    }
  // One instantiation per window side and Sobel size, so every loop over rows unrolls and the
  // window's ages stay in registers.
  run_ = n == 3 ? std::array{&CpuAvx512Detector::run<3, 3>, &CpuAvx512Detector::run<5, 3>, &CpuAvx512Detector::run<7, 3>,
                             &CpuAvx512Detector::run<9, 3>}[static_cast<std::size_t>(l - 1)]
                : std::array{&CpuAvx512Detector::run<5, 5>, &CpuAvx512Detector::run<7, 5>, &CpuAvx512Detector::run<9, 5>,
                             &CpuAvx512Detector::run<11, 5>}[static_cast<std::size_t>(l - 2)];
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      const auto w = static_cast<std::int16_t>(tables_.weights[static_cast<std::size_t>(r * m + c)]);
      weights_[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] = w;
      weights_[static_cast<std::size_t>(r)][static_cast<std::size_t>(8 + c)] = w;
    }
}

void CpuAvx512Detector::clamp_old_ages(std::uint32_t now) {
  const std::uint32_t limit = 2 * refresh_period_;
  for (std::uint32_t& s : stamps_)
    if (now - s >= limit) s = now - limit;
  for (std::uint32_t& s : thresholds_)  // only guesses, but kept from wrapping into new ones
    if (now - s >= limit) s = now - limit;
  clamped_any_ = true;
}

void CpuAvx512Detector::import_surface(const std::uint64_t* numbers, std::uint64_t applied) {
  // As run() keeps them: a pixel fired fewer than 2·period events ago has its exact age; older
  // and never-fired pixels and the margin are as old as a clamped pixel. The next clamp comes
  // within a period, so ages stay below 3·period. The guesses start over.
  const std::uint32_t limit = 2 * refresh_period_;
  const auto now32 = static_cast<std::uint32_t>(applied);
  std::fill(stamps_.begin(), stamps_.end(), now32 - limit);
  std::fill(thresholds_.begin(), thresholds_.end(), now32 - limit);
  std::copy(numbers, numbers + sequence_numbers_.size(), sequence_numbers_.begin());
  const auto w = static_cast<std::size_t>(geometry_.width), h = static_cast<std::size_t>(geometry_.height);
  const auto l = static_cast<std::size_t>(parameters_.radius);
  const std::size_t planes = parameters_.split_polarity ? 2 : 1;
  clamped_any_ = false;
  const std::uint64_t* number = sequence_numbers_.data();
  for (std::size_t plane = 0; plane < planes; ++plane)
    for (std::size_t y = 0; y < h; ++y) {
      std::uint32_t* stamps = stamps_.data() + plane * plane_ + (y + l) * stride_ + l;
      for (std::size_t x = 0; x < w; ++x, ++number) {
        if (*number == 0) continue;
        if (applied - *number >= limit) {
          clamped_any_ = true;  // its order among the old ones is on the 64-bit surface only
          continue;
        }
        stamps[x] = static_cast<std::uint32_t>(*number);
      }
    }
  sequence_ = applied;
}

CpuCornerDetector::Surface CpuAvx512Detector::surface() const {
  return {sequence_numbers_.data(), static_cast<int>(geometry_.width), static_cast<int>(geometry_.height), parameters_.split_polarity ? 2 : 1};
}

namespace {

IMD_AVX512 inline std::int64_t horizontal_sum(__m128i v) {
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0x4e));
  v = _mm_add_epi32(v, _mm_shuffle_epi32(v, 0xb1));
  return _mm_cvtsi128_si32(v);
}

}  // namespace

template <int side, int n>
IMD_AVX512 std::int64_t CpuAvx512Detector::score(const std::uint32_t* rows) const {
  constexpr int m = side + 1 - n;
  __m256i sums[side];
  for (int r = 0; r < side; ++r)
    sums[r] = _mm256_cvtepi8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row_sums_[rows[r]].data())));
  __m256i taps[n];
  for (int a = 0; a < n; ++a) taps[a] = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(vertical_taps_[static_cast<std::size_t>(a)].data()));
  __m256i squares = _mm256_setzero_si256(), products = _mm256_setzero_si256();
  for (int r = 0; r < m; ++r) {
    __m256i g = _mm256_mullo_epi16(taps[0], sums[r]);  // lanes 0..7: gy, 8..15: gx
    for (int a = 1; a < n; ++a) g = _mm256_add_epi16(g, _mm256_mullo_epi16(taps[a], sums[r + a]));
    const __m256i w = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(weights_[static_cast<std::size_t>(r)].data()));
    squares = _mm256_add_epi32(squares, _mm256_madd_epi16(_mm256_mullo_epi16(g, g), w));
    const __m256i swapped = _mm256_permute2x128_si256(g, g, 0x01);
    products = _mm256_add_epi32(products, _mm256_madd_epi16(_mm256_mullo_epi16(g, swapped), w));
  }
  // squares: int32 lanes 0..3 sum w·gy², lanes 4..7 w·gx²; products: lanes 0..3 w·gx·gy.
  const __m128i yy4 = _mm256_castsi256_si128(squares), xx4 = _mm256_extracti128_si256(squares, 1);
  const __m128i xy4 = _mm256_castsi256_si128(products);
  const std::int64_t xx = horizontal_sum(xx4), yy = horizontal_sum(yy4), xy = horizontal_sum(xy4);
  const std::int64_t det = xx * yy - xy * xy, trace = xx + yy;
  return kKDenominator * det - tables_.k_numerator * trace * trace;
}

void CpuAvx512Detector::process(EventSpan events, std::vector<CornerEvent>& out) {
  const std::size_t first = out.size();
  out.resize(first + events.size());
  const std::size_t done = (this->*run_)(events, nullptr, out.data() + first, nullptr);
  out.resize(first + done);
  if (done < events.size()) throw std::invalid_argument("event outside the sensor");
}

void CpuAvx512Detector::score_subset(EventSpan events, const std::uint8_t* scored, std::int64_t* scores) {
  if ((this->*run_)(events, scored, nullptr, scores) < events.size()) throw std::invalid_argument("event outside the sensor");
}

template <int side, int n>
IMD_AVX512 std::size_t CpuAvx512Detector::run(EventSpan events, const std::uint8_t* scored, CornerEvent* corners, std::int64_t* scores) {
  constexpr int l = side / 2;
  const auto w = static_cast<int>(geometry_.width), h = static_cast<int>(geometry_.height);
  const auto q = static_cast<std::uint32_t>(parameters_.window_events);
  const std::uint32_t fresh_limit = 2 * refresh_period_;  // ages below it are exact
  const auto in_window = static_cast<__mmask16>((1u << side) - 1);
  const __m512i all_ones = _mm512_set1_epi32(-1);
  std::uint32_t rows[16];
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    if (!geometry_.contains(e.x, e.y)) return i;
    const std::size_t polarity_plane = parameters_.split_polarity ? e.p : 0;
    const std::size_t pixel = static_cast<std::size_t>(e.y) * w + e.x + polarity_plane * w * h;
    const std::uint64_t now = ++sequence_;
    const auto now32 = static_cast<std::uint32_t>(now);
    if (now % refresh_period_ == 0) clamp_old_ages(now32);
    std::uint32_t* stamps = stamps_.data() + polarity_plane * plane_;
    if (scored && !scored[i]) {  // only the surface changes
      stamps[static_cast<std::size_t>(e.y + l) * stride_ + e.x + l] = now32;
      sequence_numbers_[pixel] = now;
      continue;
    }
    // With a margin of l, the window's top-left pixel sits at the event's own coordinates.
    const std::uint32_t* top_left = stamps + static_cast<std::size_t>(e.y) * stride_ + e.x;
    const __m512i now_v = _mm512_set1_epi32(static_cast<int>(now32));
    __m512i ages[side];
    for (int r = 0; r < side; ++r)
      ages[r] = _mm512_mask_sub_epi32(all_ones, in_window, now_v, _mm512_maskz_loadu_epi32(in_window, top_left + r * stride_));
    // The event's own age is 0; set in the register, and stored after the loads, since a wide
    // load over a just-stored word would wait for the store instead of forwarding it.
    ages[l] = _mm512_mask_mov_epi32(ages[l], 1u << l, _mm512_setzero_si512());
    stamps[static_cast<std::size_t>(e.y + l) * stride_ + e.x + l] = now32;
    sequence_numbers_[pixel] = now;
    // The first guess: the newest threshold among the pixel and its eight neighbours, whose
    // windows overlap this one almost entirely.
    std::uint32_t* threshold = thresholds_.data() + polarity_plane * plane_ + static_cast<std::size_t>(e.y + l) * stride_ + e.x + l;
    std::uint32_t oldest = fresh_limit - 1;  // the patch is every pixel at most this old
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) oldest = std::min(oldest, now32 - threshold[dy * static_cast<std::ptrdiff_t>(stride_) + dx]);
    // A bracket around the answer: count(below) < q <= count(enough), ages being unique.
    std::int64_t below = -1, enough = oldest;
    std::uint32_t below_count = 0, enough_count = count_within<side>(ages, oldest);
    bool exact_fallback = false;
    if (enough_count < q) {
      below = enough;
      below_count = enough_count;
      enough = fresh_limit - 1;
      enough_count = count_within<side>(ages, fresh_limit - 1);
    }
    if (enough_count <= q && enough == fresh_limit - 1) {
      // Every fresh pixel is in; so would clamped ones be, whose order 32 bits no longer know.
      oldest = fresh_limit - 1;
      exact_fallback = clamped_any_ && enough_count < q;
      ++(exact_fallback ? statistics_.exact_fallback : statistics_.all_fresh);
    } else {
      ++(enough_count == q ? statistics_.guess_exact
         : enough_count - q <= kStepLimit || (below >= 0 && q - below_count <= kStepLimit) ? statistics_.guess_stepped
                                                                                          : statistics_.searched);
      // Narrow the bracket by interpolating the count between its ends (bisecting once that
      // has not converged) until one end is a few ages off; then step from that end.
      for (int round = 0;; ++round) {
        if (enough_count - q <= kStepLimit) {  // drop the oldest ones, one at a time
          oldest = static_cast<std::uint32_t>(enough);
          for (std::uint32_t k = q; k < enough_count; ++k) oldest = oldest_within<side>(ages, oldest) - 1;
          break;
        }
        if (below >= 0 && q - below_count <= kStepLimit) {  // take the next newest, one at a time
          oldest = static_cast<std::uint32_t>(below);
          for (std::uint32_t k = below_count; k < q; ++k) oldest = newest_beyond<side>(ages, oldest);
          break;
        }
        const std::int64_t span = enough - below;
        const std::int64_t step = round < kInterpolationRounds
                                      ? span * (q - below_count) / (enough_count - below_count)
                                      : span / 2;
        const std::int64_t middle = below + std::clamp<std::int64_t>(step, 1, span - 1);
        const std::uint32_t c = count_within<side>(ages, static_cast<std::uint32_t>(middle));
        if (c >= q) {
          enough = middle;
          enough_count = c;
        } else {
          below = middle;
          below_count = c;
        }
      }
    }
    if (!exact_fallback) *threshold = now32 - oldest;
    if (exact_fallback) {
      const std::uint64_t* surface = sequence_numbers_.data() + polarity_plane * w * h;
      const WindowBounds b = clipped_window(e.x, e.y, l, w, h);
      patch_rows(surface, w, e.x, e.y, l, b, oldest_in_patch(surface, w, b, now, q, scratch_), rows);
    } else {
      const __m512i limit = _mm512_set1_epi32(static_cast<int>(oldest));
      for (int r = 0; r < side; ++r) rows[r] = _mm512_cmple_epu32_mask(ages[r], limit);
    }
    const std::int64_t s = score<side, n>(rows);
    if (scored) {
      *scores++ = s;
    } else {
      // Field by field, as in the strips' write-back: a whole-record assignment stalls.
      corners->event = e;
      corners->score = s;
      corners->corner = s > tables_.threshold;
      ++corners;
    }
  }
  return events.size();
}

}  // namespace imd
