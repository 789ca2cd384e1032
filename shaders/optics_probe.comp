#version 450
// Test probe: evaluates optics.glsl's integratePiece and psi on a list of
// segment parameters, for tests/vk/optics_glsl_test.cpp.
#extension GL_GOOGLE_include_directive : require
#include "optics.glsl"

layout(local_size_x = 64) in;
struct Probe {
  vec4 lengthTau;  // L, tauFront, tauBack, model
  vec4 cFront;     // rgb, glow
  vec4 cBack;
};
layout(std430, binding = 0) readonly buffer In { Probe probes[]; };
layout(std430, binding = 1) writeonly buffer Out { vec4 results[]; };  // 2 per probe: piece, (psi, 0, 0, 0)
layout(push_constant) uniform Count { uint n; } count;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= count.n) return;
  Probe p = probes[i];
  float L = p.lengthTau.x, tf = p.lengthTau.y, tb = p.lengthTau.z;
  results[2u * i] = integratePiece(L, tf, tb, p.cFront.rgb, p.cBack.rgb, int(p.lengthTau.w), int(p.cFront.w));
  results[2u * i + 1u] = vec4(psi(tb * L, tf * L), 0.0, 0.0, 0.0);
}
