#version 450
// Sorts a run of 64-bit keys ascending in place, for the parallel prepare pass
// (prepare_events_parallel.comp): a bitonic network whose stages of distance below BLOCK run in
// shared memory, one workgroup per block, so that only the wide stages cost a dispatch each. The
// run is a power of two of at least BLOCK keys. Three passes, chosen by the PASS specialisation
// constant, one compare-exchange per invocation and stage:
//   0: each block sorted on its own, ascending or descending as the network's first merge wants;
//   1: one stage of distance `distance` (at least BLOCK) of the merge of sequences of `stage`
//      keys, across the run;
//   2: the rest of that merge within each block (distances BLOCK/2 down to 1).
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

// 256 invocations (a block of 512 keys, 4 KiB of shared memory): within every GPU's limits.
layout(local_size_x = 256) in;
layout(constant_id = 0) const int PASS = 0;
const uint BLOCK = 512u;

layout(std430, set = 0, binding = 0) buffer Keys { uint64_t keys[]; };

layout(push_constant) uniform Parameters {
  uint stage;     // the length of the sequences being merged (passes 1 and 2)
  uint distance;  // between the keys compared (pass 1)
} params;

shared uint64_t block[BLOCK];

// The first of the pair this invocation orders at `distance`, among pairs numbered t.
uint pair_first(uint t, uint distance) { return 2u * t - (t & (distance - 1u)); }

// Orders block[i] and block[i + distance]: ascending where the key's place in the run lies in an
// ascending half of a sequence of `stage` keys.
void order_in_block(uint i, uint distance, uint stage, uint block_first) {
  const uint64_t a = block[i], b = block[i + distance];
  if ((a > b) == (((block_first + i) & stage) == 0u)) {
    block[i] = b;
    block[i + distance] = a;
  }
}

void main() {
  const uint t = gl_LocalInvocationID.x;
  const uint block_first = gl_WorkGroupID.x * BLOCK;
  if (PASS == 1) {
    const uint i = pair_first(gl_GlobalInvocationID.x, params.distance);
    const uint64_t a = keys[i], b = keys[i + params.distance];
    if ((a > b) == ((i & params.stage) == 0u)) {
      keys[i] = b;
      keys[i + params.distance] = a;
    }
    return;
  }
  block[t] = keys[block_first + t];
  block[t + BLOCK / 2u] = keys[block_first + t + BLOCK / 2u];
  barrier();
  if (PASS == 0) {
    for (uint stage = 2u; stage <= BLOCK; stage <<= 1)
      for (uint distance = stage >> 1; distance > 0u; distance >>= 1) {
        order_in_block(pair_first(t, distance), distance, stage, block_first);
        barrier();
      }
  } else {
    for (uint distance = BLOCK >> 1; distance > 0u; distance >>= 1) {
      order_in_block(pair_first(t, distance), distance, params.stage, block_first);
      barrier();
    }
  }
  keys[block_first + t] = block[t];
  keys[block_first + t + BLOCK / 2u] = block[t + BLOCK / 2u];
}
