#version 450
// The corner decision of each scored event, for the device-side interface: 1 where the exact
// score is above the threshold (VulkanCornerDetector::record).
#extension GL_EXT_shader_explicit_arithmetic_types_int64 : require

layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer Scores { int64_t scores[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Corners { uint corners[]; };

layout(push_constant) uniform Parameters {
  int64_t threshold;
  uint count;
} params;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  if (i < params.count) corners[i] = scores[i] > params.threshold ? 1u : 0u;
}
