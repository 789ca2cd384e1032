#version 450
// The nearest opaque surface per pixel (depth test on the depth along the
// view direction): its colour, lit as the exact integrator lights it
// (shading.glsl: c D + S, the normal interpolated barycentrically and
// normalised), with transmittance 0, into the framebuffer, and the ray
// parameter t of the hit (pt.frag's: distance from the eye in perspective,
// depth orthographically) into the image the tets' fragments stop at
// (pt_objects.glsl). The point is the rasterizer's perspective-correct
// interpolation of the triangle's corners at the pixel's sample point, the
// tets' sample point: exact up to float.
#extension GL_GOOGLE_include_directive : require
#define VKVR_LIGHTING_BINDING 0
#include "optics.glsl"
#include "shading.glsl"

layout(push_constant) uniform OpaqueCamera {
  vec4 w;      // toward the eye
  vec4 range;  // near, far, 1 for perspective, 0
} cam;

layout(location = 0) smooth in vec3 position;
layout(location = 1) smooth in vec3 shadingNormal;
layout(location = 2) flat in vec4 surfaceColor;

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outT;

void main() {
  float depth = dot(position, -cam.w.xyz);
  if (!(depth >= cam.range.x && depth < cam.range.y)) discard;  // the rays' [near, far)
  bool perspective = cam.range.z != 0.0;
  vec3 toEye = perspective ? -normalize(position) : cam.w.xyz;
  vec3 c = surfaceColor.rgb;
  float len = length(shadingNormal);
  if (surfaceColor.w != 0.0 && len > 0.0) {
    vec3 D, S;
    lightFactors(shadingNormal / len, position, toEye, D, S);
    c = c * D + S;
  }
  outColor = vec4(c, 0.0);
  outT = perspective ? length(position) : depth;
  gl_FragDepth = depth / cam.range.y;
}
