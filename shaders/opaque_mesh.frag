#version 450
// The nearest opaque surface per pixel (depth test on the depth along the
// view direction): its colour, lit as the exact integrator lights it
// (shading.glsl: c D + S, the normal interpolated barycentrically and
// normalised), with transmittance 0, into the framebuffer, and the ray
// parameter t of the hit (pt.frag's: distance from the eye in perspective,
// depth orthographically) into the image the volume pass stops at.
// Coverage, hit point and weights are the exact integrator's ray-triangle
// test (exact/surface_hits.h) on this pixel's ray, not the rasterizer's: its
// fixed-point edges (1/256 pixel on lavapipe) would give a sample near a
// crease the neighbour's normal. The corners come in ascending id order, so
// an edge shared by two triangles gives both the same float weight and no
// sample between them is lost (the drawn triangles are dilated on the host).
#extension GL_GOOGLE_include_directive : require
#define VKVR_LIGHTING_BINDING 0
#include "optics.glsl"
#include "shading.glsl"

layout(push_constant) uniform OpaqueCamera {
  vec4 u, v, w;    // camera basis, w toward the eye
  vec4 window;     // left, right, bottom, top on the view plane
  vec4 viewport;   // width, height, pixel shift x, y (pt.frag's)
  vec4 range;      // near, far, view plane distance, 1 for perspective
} cam;

// Per triangle, corners 0, 1, 2 in ascending id order: their positions
// relative to the eye Q (xyz of texels 0-2, with edge E01 in their w), edges
// E02 and E12 (texels 3, 4; made in double on the host, so a shared edge is
// the same float in both triangles), their normals (texels 5-7: the face
// normal thrice or the file's vertex normals; 0: none) and the colour
// (texel 8: rgb, w = 1 where shaded).
layout(std430, set = 0, binding = 1) readonly buffer Triangles { vec4 texels[]; };
const uint kTexels = 9u;

layout(location = 0) flat in uint triangle;

layout(location = 0) out vec4 outColor;
layout(location = 1) out float outT;

void main() {
  bool perspective = cam.range.w != 0.0;
  // This pixel's ray relative to the eye (pt.frag's pixelRay).
  vec2 px = gl_FragCoord.xy - cam.viewport.zw;
  vec2 xy = vec2(cam.window.x + px.x * (cam.window.y - cam.window.x) / cam.viewport.x,
                 cam.window.w - px.y * (cam.window.w - cam.window.z) / cam.viewport.y);
  vec3 o = perspective ? vec3(0.0) : xy.x * cam.u.xyz + xy.y * cam.v.xyz;
  vec3 d = perspective ? normalize(-cam.range.z * cam.w.xyz + xy.x * cam.u.xyz + xy.y * cam.v.xyz) : -cam.w.xyz;

  uint base = kTexels * triangle;
  vec4 t0 = texels[base], t1 = texels[base + 1u], t2 = texels[base + 2u];
  vec3 q0 = t0.xyz - o, q1 = t1.xyz - o, q2 = t2.xyz - o;
  vec3 e01 = vec3(t0.w, t1.w, t2.w), e02 = texels[base + 3u].xyz, e12 = texels[base + 4u].xyz;
  // Each corner's weight: the ray's side of the opposite edge, lower id first
  // (dot(d, cross(qa, qb)) written as dot(d, cross(qa, qb - qa)), which does
  // not cancel when the triangle is small beside its distance).
  float w0 = dot(d, cross(q1, e12)), w1 = -dot(d, cross(q0, e02)), w2 = dot(d, cross(q0, e01));
  float sum = w0 + w1 + w2;
  bool inside = (w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0) || (w0 <= 0.0 && w1 <= 0.0 && w2 <= 0.0);
  if (sum == 0.0 || !inside) discard;
  vec3 b = vec3(w0, w1, w2) / sum;
  float t = b.x * dot(q0, d) + b.y * dot(q1, d) + b.z * dot(q2, d);
  vec3 position = o + t * d;
  float depth = dot(position, -cam.w.xyz);
  if (!(depth >= cam.range.x && depth < cam.range.y)) discard;  // the rays' [near, far)

  vec4 surfaceColor = texels[base + 8u];
  vec3 c = surfaceColor.rgb;
  vec3 normal = b.x * texels[base + 5u].xyz + b.y * texels[base + 6u].xyz + b.z * texels[base + 7u].xyz;
  float len = length(normal);
  if (surfaceColor.w != 0.0 && len > 0.0) {
    vec3 D, S;
    lightFactors(normal / len, position, perspective ? -d : cam.w.xyz, D, S);
    c = c * D + S;
  }
  outColor = vec4(c, 0.0);
  outT = t;
  gl_FragDepth = depth / cam.range.y;
}
