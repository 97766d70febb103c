#version 450
// The corner stage on the GPU, exact: event i of a batch sees the surface as it is after events
// 0..i (DESIGN §2.2), whatever the batch size. Two entry points share this file, selected by
// the PASS specialisation constant, and both run once per step of the batch (see
// vulkan_corner_detector.hpp):
//   pass 0: the surface takes the step's last event at each pixel (the host marks them);
//   pass 1: each event rebuilds its window as of itself, walking back from the surface through
//           `previous` (the sequence number of the previous event at the same pixel, which the
//           host computes in its pass over the batch), finds the q-th newest pixel by counts
//           (bisection, interpolation, steps), and computes the exact integer Harris score with
//           the separable Sobel kernels, as corners/harris_score.cpp specifies.
// The window size, Sobel size and q are specialisation constants, so every loop has a constant
// trip count; loops over the whole window are marked [[unroll]] (lavapipe unrolls at most 32
// iterations unless asked), so the counts index the window's ages with constants.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require
#extension GL_EXT_control_flow_attributes : require

layout(local_size_x = 64) in;
layout(constant_id = 0) const int PASS = 0;
layout(constant_id = 1) const int RADIUS = 5;
layout(constant_id = 2) const int SOBEL = 5;
layout(constant_id = 3) const uint Q = 36u;
// Ages saturate here (events since a pixel fired, in 32 bits). A window whose q newest reach
// into saturated ages is decided on the 64-bit sequence numbers instead; tests lower the limit
// to exercise that path, which otherwise takes a window left alone for 2^32 events.
layout(constant_id = 4) const uint AGE_LIMIT = 0xFFFFFFFEu;
// What pass 1 computes: the score (0), or for bench_corners' floors, which are not scores, nothing
// past reading the event (1: the host's work, transfers and dispatches alone) or the window's
// ages only (2).
layout(constant_id = 5) const uint WORK = 0u;
const uint WORK_NONE = 1u, WORK_WINDOW = 2u;
const int SIDE = 2 * RADIUS + 1;
const int RESPONSE = SIDE + 1 - SOBEL;

// What changes from batch to batch lives in a buffer, so that command buffers are recorded once.
layout(std430, set = 0, binding = 5) readonly buffer Batch {
  uint64_t base_sequence;   // sequence number of the event before the batch's first
  uint count;               // events in the batch
} batch;

layout(push_constant) uniform Parameters {
  uint width;
  uint height;
  uint split_polarity;      // 1: one surface plane per polarity
  uint weights_offset;      // into `tables`, after kernel_x and kernel_y
  int k_numerator;
  int k_denominator;
  uint step_size;
  uint step_first;          // the step's first event in the batch
} params;

// Per event: x | y << 16, and polarity | last-at-its-pixel << 1.
layout(std430, set = 0, binding = 0) readonly buffer Events { uvec2 events[]; };
layout(std430, set = 0, binding = 1) buffer Surface { uint64_t surface[]; };
layout(std430, set = 0, binding = 2) readonly buffer Previous { uint64_t previous[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Scores { int64_t scores[]; };
// kernel_x (n²), kernel_y (n²), weights (m²): kernel_x[0][b] is the derivative row d[b],
// kernel_y[0][b] the smoothing row s[b], and kernel_x[a][b] = s[a]·d[b].
layout(std430, set = 0, binding = 4) readonly buffer Tables { int tables[]; };

const uint NEVER = 0xFFFFFFFFu;  // the age of a pixel that has not fired (or lies off the sensor)

uint plane_offset(uint p) { return params.split_polarity != 0u ? p * params.width * params.height : 0u; }

// The sequence number of the newest event at `pixel` up to and including event `sequence`.
uint64_t as_of(uint pixel, uint64_t sequence) {
  uint64_t s = surface[pixel];
  while (s > sequence) s = previous[uint(s - batch.base_sequence - 1ul)];
  return s;
}

// as_of for the pixel at row r, column c of the window around (x, y); 0 off the sensor.
uint64_t window_as_of(uint x, uint y, int r, int c, uint plane, uint64_t sequence) {
  const int px = int(x) + c - RADIUS, py = int(y) + r - RADIUS;
  if (px < 0 || py < 0 || px >= int(params.width) || py >= int(params.height)) return 0ul;
  return as_of(plane + uint(py) * params.width + uint(px), sequence);
}

// Ages (events since the pixel fired, as of this invocation's event) of the window's pixels.
uint ages[SIDE * SIDE];

const uint STEP_LIMIT = 6u;            // pixels off the answer that are stepped over one at a time
const uint INTERPOLATION_ROUNDS = 4u;  // before the search falls back to bisection

// Four accumulators each: a CPU device runs these as chains of vector operations, and one
// accumulator would make every step wait for the one before.
uint count_within(uint limit) {
  uvec4 n = uvec4(0u);
  [[unroll]] for (int k = 0; k < SIDE * SIDE; ++k) n[k % 4] += ages[k] <= limit ? 1u : 0u;
  return n.x + n.y + n.z + n.w;
}

// The oldest age at most `limit`, and the newest beyond it.
uint oldest_within(uint limit) {
  uvec4 oldest = uvec4(0u);
  [[unroll]] for (int k = 0; k < SIDE * SIDE; ++k) oldest[k % 4] = max(oldest[k % 4], ages[k] <= limit ? ages[k] : 0u);
  return max(max(oldest.x, oldest.y), max(oldest.z, oldest.w));
}

uint newest_beyond(uint limit) {
  uvec4 newest = uvec4(NEVER);
  [[unroll]] for (int k = 0; k < SIDE * SIDE; ++k) newest[k % 4] = min(newest[k % 4], ages[k] > limit ? ages[k] : NEVER);
  return min(min(newest.x, newest.y), min(newest.z, newest.w));
}

void main() {
  const uint i = params.step_first + gl_GlobalInvocationID.x;
  if (gl_GlobalInvocationID.x >= params.step_size || i >= batch.count) return;
  const uvec2 e = events[i];
  const uint x = e.x & 0xFFFFu, y = e.x >> 16;
  const uint plane = plane_offset(e.y & 1u);
  const uint64_t sequence = batch.base_sequence + uint64_t(i) + 1ul;
  if (PASS == 0) {
    if ((e.y & 2u) != 0u) surface[plane + y * params.width + x] = sequence;
    return;
  }
  if (WORK == WORK_NONE) {
    scores[i] = int64_t(x + y);
    return;
  }
  // Ages (events since the pixel fired, as of this event), saturated at AGE_LIMIT.
  uint fired = 0u, unsaturated = 0u;
  for (int r = 0; r < SIDE; ++r)
    for (int c = 0; c < SIDE; ++c) {
      const uint64_t s = window_as_of(x, y, r, c, plane, sequence);
      const uint age = s != 0ul ? uint(min(sequence - s, uint64_t(AGE_LIMIT))) : NEVER;
      ages[r * SIDE + c] = age;
      fired += age != NEVER ? 1u : 0u;
      unsaturated += age < AGE_LIMIT ? 1u : 0u;
    }
  if (WORK == WORK_WINDOW) {
    scores[i] = int64_t(fired + unsaturated);
    return;
  }
  // The patch as one bit mask per row.
  uint rows[SIDE];
  if (fired > Q && unsaturated < Q) {
    // The q newest reach into saturated ages: the patch is the pixels at or after the q-th
    // newest sequence number, found by bisection on the 64-bit numbers themselves.
    uint64_t window[SIDE * SIDE];
    for (int r = 0; r < SIDE; ++r)
      for (int c = 0; c < SIDE; ++c) window[r * SIDE + c] = window_as_of(x, y, r, c, plane, sequence);
    uint64_t oldest = 1ul, beyond = sequence + 1ul;  // q <= count(>= oldest), count(>= beyond) = 0 < q
    while (beyond - oldest > 1ul) {
      const uint64_t middle = oldest + (beyond - oldest) / 2ul;
      uint n = 0u;
      for (int k = 0; k < SIDE * SIDE; ++k) n += window[k] >= middle ? 1u : 0u;
      if (n >= Q) oldest = middle;
      else beyond = middle;
    }
    for (int r = 0; r < SIDE; ++r) {
      uint bits = 0u;
      for (int c = 0; c < SIDE; ++c) bits |= window[r * SIDE + c] >= oldest ? (1u << c) : 0u;
      rows[r] = bits;
    }
  } else {
    // The patch: the q newest (smallest ages); every fired pixel when at most q have fired. The
    // limit is any age within which exactly q pixels lie (ages are unique), found as on the CPU:
    // bisection on the bit length brackets it within a power of two, then interpolation on the
    // counts narrows the bracket until one end is a few pixels off, and steps finish from there.
    uint limit = NEVER - 1u;
    if (fired > Q) {
      // count(age <= below) < q <= count(age <= enough). Up to the bracket's end ages are unique
      // (saturated ones all equal AGE_LIMIT), so only the own pixel has age 0.
      uint below = 0u, enough = AGE_LIMIT - 1u;
      uint below_count = 1u, enough_count = unsaturated;
      if (below_count >= Q) {
        enough = 0u;
        enough_count = below_count;
      } else {
        uint low = 0u, high = 32u;  // as bit lengths: below = 2^low - 1, enough = 2^high - 1
        while (high - low > 1u) {
          const uint middle = (low + high) / 2u;
          const uint bound = (1u << middle) - 1u;
          if (bound >= enough) {  // beyond the bracket already
            high = middle;
            continue;
          }
          const uint n = count_within(bound);
          if (n >= Q) {
            high = middle;
            enough = bound;
            enough_count = n;
          } else {
            low = middle;
            below = bound;
            below_count = n;
          }
        }
      }
      for (uint round = 0u;; ++round) {
        if (enough_count - Q <= STEP_LIMIT) {  // drop the oldest, one at a time
          limit = enough;
          for (uint k = Q; k < enough_count; ++k) limit = oldest_within(limit) - 1u;
          break;
        }
        if (Q - below_count <= STEP_LIMIT) {  // take the next newest, one at a time
          limit = below;
          for (uint k = below_count; k < Q; ++k) limit = newest_beyond(limit);
          break;
        }
        const uint span = enough - below;
        const uint step = round < INTERPOLATION_ROUNDS
                              ? uint(uint64_t(span) * uint64_t(Q - below_count) / uint64_t(enough_count - below_count))
                              : span / 2u;
        const uint middle = below + clamp(step, 1u, span - 1u);
        const uint n = count_within(middle);
        if (n >= Q) {
          enough = middle;
          enough_count = n;
        } else {
          below = middle;
          below_count = n;
        }
      }
    }
    for (int r = 0; r < SIDE; ++r) {
      uint bits = 0u;
      for (int c = 0; c < SIDE; ++c) bits |= ages[r * SIDE + c] <= limit ? (1u << c) : 0u;
      rows[r] = bits;
    }
  }
  // Separable Sobel: per column c of the response, the rows' horizontal smoothing and derivative
  // sums, then vertical sums; weighted squares accumulate exactly in 32 bits (|g| <= 96, and
  // the weights sum to about 1024).
  int smoothing[SOBEL], derivative[SOBEL];
  for (int b = 0; b < SOBEL; ++b) {
    derivative[b] = tables[b];
    smoothing[b] = tables[SOBEL * SOBEL + b];
  }
  int xx = 0, xy = 0, yy = 0;
  for (int c = 0; c < RESPONSE; ++c) {
    int s[SIDE], d[SIDE];
    for (int r = 0; r < SIDE; ++r) {
      s[r] = 0;
      d[r] = 0;
      for (int b = 0; b < SOBEL; ++b)
        if (((rows[r] >> uint(c + b)) & 1u) != 0u) {
          s[r] += smoothing[b];
          d[r] += derivative[b];
        }
    }
    for (int r = 0; r < RESPONSE; ++r) {
      int gx = 0, gy = 0;
      for (int a = 0; a < SOBEL; ++a) {
        gx += smoothing[a] * d[r + a];
        gy += derivative[a] * s[r + a];
      }
      const int w = tables[params.weights_offset + uint(r * RESPONSE + c)];
      xx += w * gx * gx;
      xy += w * gx * gy;
      yy += w * gy * gy;
    }
  }
  const int64_t det = int64_t(xx) * int64_t(yy) - int64_t(xy) * int64_t(xy), trace = int64_t(xx) + int64_t(yy);
  scores[i] = int64_t(params.k_denominator) * det - int64_t(params.k_numerator) * trace * trace;
}
