#version 450
// The corner stage on the GPU, exact: event i of a batch sees the surface as it is after events
// 0..i (DESIGN §2.2), whatever the batch size. Two entry points share this file, selected by
// the PASS specialisation constant:
//   pass 0: the surface takes the batch's last event at each pixel (the host marks them);
//   pass 1: each event rebuilds its window as of itself, walking back from the surface through
//           `previous` (the sequence number of the previous event at the same pixel, which the
//           host computes in its pass over the batch), takes the q newest pixels as the patch and
//           computes the exact integer Harris score, as corners/harris_score.cpp does.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 64) in;
layout(constant_id = 0) const int PASS = 0;

// What changes from batch to batch lives in a buffer, so that command buffers are recorded once.
layout(std430, set = 0, binding = 5) readonly buffer Batch {
  uint64_t base_sequence;   // sequence number of the event before the batch's first
  uint count;               // events in the batch
} batch;

layout(push_constant) uniform Parameters {
  uint width;
  uint height;
  uint radius;              // l
  uint window_events;       // q
  uint sobel_size;          // n
  uint response_side;       // 2l + 2 - n
  uint split_polarity;      // 1: one surface plane per polarity
  uint weights_offset;      // into `tables`, after kernel_x and kernel_y
  int k_numerator;
  int k_denominator;
} params;

// Per event: x | y << 16, and polarity | last-at-its-pixel << 1.
layout(std430, set = 0, binding = 0) readonly buffer Events { uvec2 events[]; };
layout(std430, set = 0, binding = 1) buffer Surface { uint64_t surface[]; };
layout(std430, set = 0, binding = 2) readonly buffer Previous { uint64_t previous[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Scores { int64_t scores[]; };
// kernel_x (n²), kernel_y (n²), weights (m²).
layout(std430, set = 0, binding = 4) readonly buffer Tables { int tables[]; };

const uint MAX_Q = 128u;
const uint MAX_SIDE = 31u;

uint plane_offset(uint p) { return params.split_polarity != 0u ? p * params.width * params.height : 0u; }

// The sequence number of the newest event at `pixel` up to and including event `sequence`.
uint64_t as_of(uint pixel, uint64_t sequence) {
  uint64_t s = surface[pixel];
  while (s > sequence) s = previous[uint(s - batch.base_sequence - 1ul)];
  return s;
}

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i >= batch.count) return;
  const uvec2 e = events[i];
  const uint x = e.x & 0xFFFFu, y = e.x >> 16;
  const uint plane = plane_offset(e.y & 1u);
  const uint64_t sequence = batch.base_sequence + uint64_t(i) + 1ul;
  if (PASS == 0) {
    if ((e.y & 2u) != 0u) surface[plane + y * params.width + x] = sequence;
    return;
  }
  const int l = int(params.radius), side = 2 * l + 1;
  // The q largest sequence numbers of the window: a sorted list, largest first.
  uint64_t top[MAX_Q];
  uint kept = 0u;
  const uint q = params.window_events;
  for (int dy = -l; dy <= l; ++dy)
    for (int dx = -l; dx <= l; ++dx) {
      const int px = int(x) + dx, py = int(y) + dy;
      if (px < 0 || py < 0 || px >= int(params.width) || py >= int(params.height)) continue;
      const uint64_t s = as_of(plane + uint(py) * params.width + uint(px), sequence);
      if (s == 0ul) continue;
      if (kept == q && s <= top[q - 1u]) continue;
      uint k = kept < q ? kept++ : q - 1u;
      while (k > 0u && top[k - 1u] < s) {
        top[k] = top[k - 1u];
        --k;
      }
      top[k] = s;
    }
  const uint64_t newest_kept = kept == 0u ? ~0ul : top[kept - 1u];
  // The patch as one bit mask per row: pixel (row, col) is in it iff its event is among the q newest.
  uint rows[MAX_SIDE];
  for (int r = 0; r < side; ++r) {
    uint bits = 0u;
    const int py = int(y) + r - l;
    if (py >= 0 && py < int(params.height))
      for (int c = 0; c < side; ++c) {
        const int px = int(x) + c - l;
        if (px < 0 || px >= int(params.width)) continue;
        const uint64_t s = as_of(plane + uint(py) * params.width + uint(px), sequence);
        if (s != 0ul && s >= newest_kept) bits |= 1u << c;
      }
    rows[r] = bits;
  }
  const int n = int(params.sobel_size), m = int(params.response_side);
  int64_t xx = 0l, xy = 0l, yy = 0l;
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) {
      int gx = 0, gy = 0;
      for (int a = 0; a < n; ++a) {
        const uint row = rows[r + a] >> c;
        for (int b = 0; b < n; ++b)
          if ((row & (1u << b)) != 0u) {
            gx += tables[a * n + b];
            gy += tables[n * n + a * n + b];
          }
      }
      const int64_t weight = int64_t(tables[params.weights_offset + uint(r * m + c)]);
      xx += weight * int64_t(gx * gx);
      xy += weight * int64_t(gx * gy);
      yy += weight * int64_t(gy * gy);
    }
  const int64_t det = xx * yy - xy * xy, trace = xx + yy;
  scores[i] = int64_t(params.k_denominator) * det - int64_t(params.k_numerator) * trace * trace;
}
