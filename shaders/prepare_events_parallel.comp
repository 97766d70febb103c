#version 450
// The pass over a batch that prepare_events.comp makes in one invocation, made in parallel: the
// same packed events, `previous` links, last-of-step marks, carried per-pixel state and count of
// events outside the sensor. The batch's events are sorted by (pixel, index) (sort_keys.comp),
// so each pixel's events lie side by side in their order, and each sorted place reads its
// neighbours. Three passes, chosen by the PASS specialisation constant:
//   0: one key per event, pixel << 32 | index, and the largest key for each place past the
//      batch up to the sorted run's length (the dispatch's invocations);
//   1: per sorted place, the event's link (its predecessor at the pixel, or the pixel's carried
//      newest sequence number), its mark (its successor at the pixel lies in another step, or
//      the last of the pixel's events is in a step other than the carried one) and its packed
//      record;
//   2: per pixel that the batch touches, the carried state as the serial pass leaves it: the
//      newest sequence number, from the pixel's last event, and the last step, from its first
//      (the serial pass walks back, so it writes that step last). A dispatch of its own, after
//      every read of pass 1, so no place reads a value another has rewritten.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 256) in;
layout(constant_id = 0) const int PASS = 0;

// imd::Event, 16 bytes: t (two words), x | y << 16, p | reserved bytes << 8.
layout(std430, set = 0, binding = 0) readonly buffer Input { uvec4 input_events[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Events { uvec2 events[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Previous { uint64_t previous[]; };
layout(std430, set = 0, binding = 3) buffer LastSequence { uint64_t last_sequence[]; };
layout(std430, set = 0, binding = 4) buffer LastStep { uint64_t last_step[]; };
layout(std430, set = 0, binding = 5) readonly buffer Batch {
  uint64_t base_sequence;
  uint count;
} batch;
// Events outside the sensor so far; each is moved to the nearest pixel inside, as in the serial pass.
layout(std430, set = 0, binding = 6) buffer Status { uint outside; } status;
layout(std430, set = 0, binding = 7) buffer Keys { uint64_t keys[]; };

layout(push_constant) uniform Parameters {
  uint width;
  uint height;
  uint split_polarity;
  uint step_size;
  uint64_t first_step;  // the batch's first step number
} params;

// Event j's surface index and its coordinates packed as x | y << 16, moved to the nearest
// pixel inside the sensor where it lies outside.
uint pixel_of(uint j, out uint packed, out bool outside) {
  const uvec4 e = input_events[j];
  const uint x = e.z & 0xFFFFu, y = e.z >> 16;
  outside = x >= params.width || y >= params.height;
  const uint cx = min(x, params.width - 1u), cy = min(y, params.height - 1u);
  packed = cx | (cy << 16);
  const uint plane = params.split_polarity != 0u ? (e.w & 1u) * params.width * params.height : 0u;
  return plane + cy * params.width + cx;
}

uint pixel_of_key(uint64_t key) { return uint(key >> 32); }
uint index_of_key(uint64_t key) { return uint(key); }
uint64_t step_of(uint j) { return params.first_step + uint64_t(j / params.step_size); }

void main() {
  const uint s = gl_GlobalInvocationID.x;
  if (PASS == 0) {
    uint packed;
    bool outside;
    if (s < batch.count) {
      const uint pixel = pixel_of(s, packed, outside);
      if (outside) atomicAdd(status.outside, 1u);
      keys[s] = (uint64_t(pixel) << 32) | uint64_t(s);
    } else {
      keys[s] = ~0ul;
    }
    return;
  }
  if (s >= batch.count) return;
  const uint64_t key = keys[s];
  const uint pixel = pixel_of_key(key), j = index_of_key(key);
  const bool first_at_pixel = s == 0u || pixel_of_key(keys[s - 1u]) != pixel;
  const bool last_at_pixel = s + 1u == batch.count || pixel_of_key(keys[s + 1u]) != pixel;
  if (PASS == 1) {
    previous[j] = first_at_pixel ? last_sequence[pixel] : batch.base_sequence + uint64_t(index_of_key(keys[s - 1u])) + 1ul;
    const uint64_t next_step = last_at_pixel ? last_step[pixel] : step_of(index_of_key(keys[s + 1u]));
    uint packed;
    bool outside;
    pixel_of(j, packed, outside);
    events[j] = uvec2(packed, (input_events[j].w & 1u) | (next_step != step_of(j) ? 2u : 0u));
    return;
  }
  if (last_at_pixel) last_sequence[pixel] = batch.base_sequence + uint64_t(j) + 1ul;
  if (first_at_pixel) last_step[pixel] = step_of(j);
}
