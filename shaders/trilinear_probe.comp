#version 450
// Test probe: integrates one trilinear cell segment per probe with
// trilinear_cell.glsl's integrateCell, and one homogeneous piece with
// optics.glsl's homogeneousPiece, for tests/vk/optics_glsl_test.cpp.
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 64) in;
layout(constant_id = 0) const bool kUniformTable = false;
layout(binding = 2) uniform samplerBuffer transferTexels;  // raymarch_tf.glsl's layout

#include "optics.glsl"
#include "raymarch_tf.glsl"
#include "trilinear_cell.glsl"

struct Probe {
  vec4 corners0, corners1;  // the cell's corner values, index i + 2j + 4k
  vec4 entry;               // xyz: the entry in cell coordinates; w: the segment's world length
  vec4 exit;                // xyz: the exit in cell coordinates; w: optical model
  vec4 glow;                // x: glow; y, z: homogeneous piece length and tau
  vec4 color;               // the homogeneous piece's colour
};
layout(std430, binding = 0) readonly buffer In { Probe probes[]; };
layout(std430, binding = 1) writeonly buffer Out { vec4 results[]; };  // 2 per probe: cell (emitted, T), homogeneous piece
layout(push_constant) uniform Counts { uint n; int tfCount; } counts;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= counts.n) return;
  gTfCount = counts.tfCount;
  Probe p = probes[i];
  float v[8] = float[](p.corners0.x, p.corners0.y, p.corners0.z, p.corners0.w, p.corners1.x, p.corners1.y, p.corners1.z,
                       p.corners1.w);
  int model = int(p.exit.w), glow = int(p.glow.x);
  vec3 C = vec3(0.0);
  float T = 1.0;
  integrateCell(v, p.entry.xyz, p.exit.xyz, p.entry.w, model, glow, C, T);
  results[2u * i] = vec4(C, T);
  results[2u * i + 1u] = homogeneousPiece(p.glow.y, p.glow.z, p.color.rgb, model, glow);
}
