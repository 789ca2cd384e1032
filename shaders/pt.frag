#version 450
// Integrates the ray segment of one tetrahedron per fragment and outputs
// vec4(emitted, transmittance) for back-to-front blending
// (dst = src + src.a * dst; alpha holds the transmittance product).
#extension GL_GOOGLE_include_directive : require
#include "pt_common.glsl"

layout(location = 0) smooth in vec4 frontS;
layout(location = 1) smooth in vec4 backS;
layout(location = 2) noperspective in vec4 frontN;
layout(location = 3) noperspective in vec4 backN;
layout(location = 4) noperspective in float thicknessN;
layout(location = 6) flat in uint flags;
layout(location = 7) flat in vec4 belowValue;  // kAffineRegions: the table's lines around breakpoint
layout(location = 8) flat in vec4 belowSlope;
layout(location = 9) flat in vec4 aboveValue;
layout(location = 10) flat in vec4 aboveSlope;
layout(location = 11) flat in float breakpoint;
layout(location = 12) flat in vec4 tetS;
layout(location = 13) flat in vec4 tetPlane[4];

layout(location = 0) out vec4 outColor;

// The exact front and back of the tet along this pixel's ray, clipped to
// [near, far]: the entry and exit of the ray through the four barycentric
// planes. Returns false when the ray misses.
bool reconstruct(out float L, out vec4 vf, out vec4 vb) {
  vec2 px = gl_FragCoord.xy - cam.viewport.zw;
  vec2 xy = vec2(cam.window.x + px.x * (cam.window.y - cam.window.x) / cam.viewport.x,
                 cam.window.w - px.y * (cam.window.w - cam.window.z) / cam.viewport.y);
  vec3 o, d;
  if (kPerspective != 0) {
    o = vec3(0.0);
    d = normalize(-cam.depthRange.z * cam.w.xyz + xy.x * cam.u.xyz + xy.y * cam.v.xyz);
  } else {
    o = xy.x * cam.u.xyz + xy.y * cam.v.xyz;
    d = -cam.w.xyz;
  }
  float depthPerT = dot(d, -cam.w.xyz);
  float t0 = cam.depthRange.x / depthPerT, t1 = cam.depthRange.y / depthPerT;
  vec4 alpha, beta;  // lambda_k(t) = alpha_k + beta_k t
  for (int k = 0; k < 4; ++k) {
    alpha[k] = dot(tetPlane[k].xyz, o) + tetPlane[k].w;
    beta[k] = dot(tetPlane[k].xyz, d);
    if (beta[k] > 0.0) t0 = max(t0, -alpha[k] / beta[k]);
    else if (beta[k] < 0.0) t1 = min(t1, -alpha[k] / beta[k]);
    else if (alpha[k] < 0.0) return false;
  }
  if (!(t1 > t0)) return false;
  L = t1 - t0;
  vec4 lf = max(alpha + beta * t0, 0.0), lb = max(alpha + beta * t1, 0.0);
  lf /= lf.x + lf.y + lf.z + lf.w;
  lb /= lb.x + lb.y + lb.z + lb.w;
  if (kTfPre != 0) {
    vf = vb = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
      vec4 c = tfLookup(tetS[k]);
      vf += lf[k] * c;
      vb += lb[k] * c;
    }
  } else {
    vf = vec4(dot(lf, tetS), 0.0, 0.0, 0.0);
    vb = vec4(dot(lb, tetS), 0.0, 0.0, 0.0);
  }
  return true;
}

vec4 line(float s, bool above) {
  return above ? aboveValue + (s - breakpoint) * aboveSlope : belowValue + (s - breakpoint) * belowSlope;
}

// kSimpleTets with kAffineRegions: the segment from scalar sb (back)
// to sf (front) on the lines of the table, as the piece on each side of the
// breakpoint when it crosses it (average keeps one piece: its means are of the
// table's values at the two ends). Written without branches around the pieces
// (lavapipe would run both sides): the back piece is empty unless it crosses.
vec4 lineSegment(float L, float sf, float sb, bool hasBreakpoint) {
  bool crosses = hasBreakpoint && kIntegration != 3 && (sf - breakpoint) * (sb - breakpoint) < 0.0;
  bool middleAbove = 0.5 * (sf + sb) >= breakpoint;  // the region tfRegion gives the segment's middle
  bool frontAbove = crosses ? sf > breakpoint : kIntegration == 3 ? sf >= breakpoint : middleAbove;
  bool cutAbove = crosses ? frontAbove : kIntegration == 3 ? sb >= breakpoint : middleAbove;
  float cut = crosses ? breakpoint : sb;
  float frontL = crosses ? L * (sf - breakpoint) / (sf - sb) : L;
  vec4 nearer = integrateSegment(frontL, line(sf, frontAbove), line(cut, cutAbove), false, true);
  vec4 behind = integrateSegment(L - frontL, line(breakpoint, !frontAbove), line(sb, !frontAbove), false, true);
  return over(nearer, behind);
}

void main() {
  bool clipped = kSimpleTets == 0 && (flags & kFlagClipped) != 0u;
  if (kIntegration == 4 && !clipped) {
    vec4 g = kInterpScreen != 0 ? frontN : frontS;  // rgb emitted, alpha
    outColor = vec4(g.rgb, 1.0 - g.a);
    return;
  }
  float L;
  vec4 vf, vb;
  if (kInterpScreen == 0 || clipped) {
    if (!reconstruct(L, vf, vb)) discard;
  } else {
    L = thicknessN;
    vf = frontN;
    vb = backN;
  }
  vec4 seg;
  if (kIntegration == 4) {  // gouraud on a clipped tet: the average of its exact segment
    vec4 f = kTfPre != 0 ? vf : tfLookup(vf.x);
    vec4 b = kTfPre != 0 ? vb : tfLookup(vb.x);
    vec4 m = 0.5 * (f + b);
    seg = piece(L, m.a, m.a, m.rgb, m.rgb);
  } else {
    // The other pipeline keeps the table walk: its code is already large, and
    // more inlined pieces beside it multiply LLVM's compile time on lavapipe.
    if (kSimpleTets != 0 && kAffineRegions) seg = lineSegment(L, vf.x, vb.x, (flags & kFlagBreakpoint) != 0u);
    else seg = integrateSegment(L, vf, vb, (flags & kFlagSplits) != 0u, false);
  }
  outColor = seg;
}
