#version 450
// The host's pass over a batch (VulkanCornerDetector::prepare), on the device, for events the
// caller already has there (VulkanCornerDetector::record): each event is packed as the corner
// shader reads it, linked to the previous event at its pixel (`previous`: that event's sequence
// number), and marked when it is its pixel's last of its step. One invocation walks the batch
// in order, as the host does, since the links follow the events' order; the state carried
// from batch to batch (each pixel's newest sequence number and last step) stays on the device.
// prepare_events_parallel.comp gives the same in parallel; this one is the faster on a CPU device.
// Two passes, chosen by the PASS specialisation constant, each over one chunk of the batch per
// dispatch, the chunks in order: 0 links and packs them walking forward, 1 marks them walking
// back (the chunks last to first). Chunks, since lavapipe ends an invocation's loops after
// 65535 iterations in all (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), silently.
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 1) in;
layout(constant_id = 0) const int PASS = 0;

// imd::Event, 16 bytes: t (two words), x | y << 16, p | reserved bytes << 8.
layout(std430, set = 0, binding = 0) readonly buffer Input { uvec4 input_events[]; };
layout(std430, set = 0, binding = 1) buffer Events { uvec2 events[]; };
layout(std430, set = 0, binding = 2) writeonly buffer Previous { uint64_t previous[]; };
layout(std430, set = 0, binding = 3) buffer LastSequence { uint64_t last_sequence[]; };
layout(std430, set = 0, binding = 4) buffer LastStep { uint64_t last_step[]; };
layout(std430, set = 0, binding = 5) readonly buffer Batch {
  uint64_t base_sequence;
  uint count;
} batch;
// Events outside the sensor so far; each is moved to the nearest pixel inside, so that no
// buffer is read or written out of bounds, and its score means nothing.
layout(std430, set = 0, binding = 6) buffer Status { uint outside; } status;

layout(push_constant) uniform Parameters {
  uint width;
  uint height;
  uint split_polarity;
  uint step_size;
  uint64_t first_step;  // the batch's first step number
  uint chunk_first;     // this dispatch's events: chunk_first .. chunk_end - 1
  uint chunk_end;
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

void main() {
  uint packed;
  bool outside;
  if (PASS == 0) {
    for (uint j = params.chunk_first; j < params.chunk_end; ++j) {
      const uint pixel = pixel_of(j, packed, outside);
      if (outside) status.outside += 1u;
      previous[j] = last_sequence[pixel];
      last_sequence[pixel] = batch.base_sequence + uint64_t(j) + 1ul;
      events[j] = uvec2(packed, input_events[j].w & 1u);
    }
    return;
  }
  for (uint j = params.chunk_end; j > params.chunk_first;) {
    --j;
    const uint pixel = pixel_of(j, packed, outside);
    const uint64_t step = params.first_step + uint64_t(j / params.step_size);
    if (last_step[pixel] != step) {
      last_step[pixel] = step;
      events[j].y |= 2u;
    }
  }
}
