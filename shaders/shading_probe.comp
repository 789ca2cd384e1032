#version 450
// Test probe: evaluates shading.glsl's lightFactors and shadedColor on a list
// of normals, positions and views under the lighting table at binding 2, for
// tests/vk/optics_glsl_test.cpp.
#extension GL_GOOGLE_include_directive : require
#include "optics.glsl"
#define VKVR_LIGHTING_BINDING 2
#include "shading.glsl"

layout(local_size_x = 64) in;
struct Probe {
  vec4 normal;    // xyz, glow (optics.glsl's code)
  vec4 position;  // xyz, tau
  vec4 toEye;     // xyz
  vec4 color;     // rgb
};
layout(std430, binding = 0) readonly buffer In { Probe probes[]; };
layout(std430, binding = 1) writeonly buffer Out { vec4 results[]; };  // 3 per probe: D, S, shaded colour
layout(push_constant) uniform Count { uint n; } count;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= count.n) return;
  Probe p = probes[i];
  vec3 D, S;
  lightFactors(p.normal.xyz, p.position.xyz, p.toEye.xyz, D, S);
  results[3u * i] = vec4(D, 0.0);
  results[3u * i + 1u] = vec4(S, 0.0);
  results[3u * i + 2u] = vec4(shadedColor(p.color.rgb, p.position.w, D, S, int(p.normal.w)), 0.0);
}
