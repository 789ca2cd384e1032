#version 450
// Per tetrahedron, in visibility order: project the corners, classify the
// projection (Shirley & Tuchman 1990: class 1, one corner inside the triangle
// of the other three, three triangles fanned from it; class 2, two edges
// crossing, four triangles around the crossing point), compute the thick
// vertex's front and back depth and values, and write five vertices per tet:
// the thick vertex (only where the fan is drawn) and the hull ring (class 1
// repeats its first corner), which
// vk/pt_renderer.cpp's index buffer fans into four triangles (or, where the
// fragments interpolate nothing, draws as the hull alone), with one indexed
// indirect draw per group of tets that share a pipeline (DrawGroups).
#extension GL_GOOGLE_include_directive : require
#include "pt_common.glsl"

layout(local_size_x = 64) in;
layout(std430, set = 0, binding = 1) readonly buffer Order { uint order[]; };
layout(std430, set = 0, binding = 2) buffer Vertices { PtVertex verts[]; };

// The settings with a simple-tet pipeline (vk/pt_renderer.cpp's
// hasSimplePipeline) whose pieces are thinPiece's (pt_common.glsl's piece):
// exact and average with absorption_emission (no ||: Debian 12's glslang
// emits an undefined operand for it in a specialization-constant expression).
const bool kPartsByDepth = kQuantize == 0 && kIntegration != 1 && kIntegration != 2 && kIntegration != 4 &&
                           kModel == kAbsorptionEmission;

vec3 P[4];   // corners relative to the eye
vec2 S[4];   // framebuffer positions
float Z[4];  // depths
vec4 V[4];   // corner values: scalar (post) or rgb+tau (pre)
uint tetIndex;
uint tetSplits;  // kFlagSplits, kFlagBreakpoint or 0
// kAffineRegions: the table's lines below and above the tet's breakpoint s*.
vec4 belowValue = vec4(0.0), belowSlope = vec4(0.0), aboveValue = vec4(0.0), aboveSlope = vec4(0.0);
float breakpoint = 0.0;
uint base;

vec2 screenOf(vec3 q, float z) {
  float x = dot(q, cam.u.xyz), y = dot(q, cam.v.xyz);
  if (kPerspective != 0) {
    x *= cam.depthRange.z / z;
    y *= cam.depthRange.z / z;
  }
  return vec2((x - cam.window.x) / (cam.window.y - cam.window.x) * cam.viewport.x,
              (cam.window.w - y) / (cam.window.w - cam.window.z) * cam.viewport.y) + cam.viewport.zw;
}

vec4 clipOf(vec2 s, float z) {
  float w = kPerspective != 0 ? z : 1.0;  // w = depth makes smooth varyings perspective-correct
  vec2 ndc = 2.0 * s / cam.viewport.xy - 1.0;
  return vec4(ndc * w, 0.5 * w, w);
}

#ifdef VKVR_GOURAUD
// Gouraud (Shirley-Tuchman): colour and opacity of the segment at a vertex,
// from the means of its front and back values. Only the compute pipeline of
// integration=gouraud is compiled with it (shaders/CMakeLists.txt): the
// segment integral it needs would otherwise add to every variant's compile.
vec4 gouraud(vec4 f, vec4 b, float thickness) {
  vec4 cf = kTfPre != 0 ? f : tfLookup(f.x);
  vec4 cb = kTfPre != 0 ? b : tfLookup(b.x);
  vec4 m = 0.5 * (cf + cb);
  vec4 seg = piece(thickness, m.a, m.a, m.rgb, m.rgb);
  return vec4(seg.rgb, 1.0 - seg.a);
}
#endif

// The front and back values (and the thickness, misc.x) are written only
// where pt.frag interpolates them (it re-intersects every ray otherwise), and
// the flat rest of misc only at the provoking slot (pt_common.glsl).
void writeVertex(uint slot, vec4 pos, vec4 f, vec4 b, vec4 misc) {
  verts[base + slot].pos = pos;
  if (kInterpolated) {
    verts[base + slot].front = f;
    verts[base + slot].back = b;
  }
  if (kInterpolated || slot == kHullProvokingSlot) verts[base + slot].misc = misc;
}

void emit(uint slot, vec2 s, float z, vec4 f, vec4 b, float thickness, uint flags) {
#ifdef VKVR_GOURAUD
  if (flags == 0u) f = b = gouraud(f, b, thickness);
#endif
  writeVertex(slot, clipOf(s, z), f, b,
              vec4(thickness, uintBitsToFloat(tetIndex), uintBitsToFloat(flags | tetSplits), breakpoint));
}

// Unused slots (from `first` on) collapse to one point inside the view volume:
// setup drops the zero-area triangles, while a vertex outside it sends every
// triangle through lavapipe's much slower clipping path.
void cull(uint first) {
  for (uint i = first; i < kSlots; ++i) writeVertex(i, vec4(0.0, 0.0, 0.5, 1.0), vec4(0.0), vec4(0.0), vec4(0.0));
}

vec2 Sd[4];  // corners as drawn (dilated when the fragment stage reconstructs)
void emitCorner(uint slot, int k) { emit(slot, Sd[k], Z[k], V[k], V[k], 0.0, 0u); }

float cross2(vec2 a, vec2 b) { return a.x * b.y - a.y * b.x; }

// When every fragment re-intersects its ray with the tet, covering a little too
// much is harmless (outside the tet the ray misses and the fragment is
// discarded) while covering too little loses light: the rasterizer snaps
// vertices to its sub-pixel grid (1/256 pixel on lavapipe), and next to a face
// seen almost edge-on that shift is a long piece of ray. So the hull ring is
// pushed out by kDilation pixels (mitred, clamped at sharp corners).
const float kDilation = 1.0 / 64.0;
void dilateHull(int ring[4], int count) {
  for (int k = 0; k < 4; ++k) Sd[k] = S[k];
  if (kInterpolated) return;  // interpolated values must stay put
  float area = 0.0;
  for (int r = 0; r < count; ++r) area += cross2(S[ring[r]], S[ring[(r + 1) % count]]);
  float orient = area >= 0.0 ? 1.0 : -1.0;
  for (int r = 0; r < count; ++r) {
    vec2 prev = S[ring[(r + count - 1) % count]], cur = S[ring[r]], next = S[ring[(r + 1) % count]];
    vec2 e0 = cur - prev, e1 = next - cur;
    if (dot(e0, e0) == 0.0 || dot(e1, e1) == 0.0) continue;
    vec2 n0 = orient * normalize(vec2(e0.y, -e0.x)), n1 = orient * normalize(vec2(e1.y, -e1.x));
    vec2 miter = (n0 + n1) / max(1.0 + dot(n0, n1), 0.25);
    Sd[ring[r]] = cur + kDilation * miter;
  }
}

// The thick vertex where the eye ray through screen point s meets the points
// A and B (each given by weights of the corners), front = the nearer. Only the
// fanned triangles use it (kInterpolated); the hull alone does not.
void emitThick(uint slot, vec2 s, vec4 wa, vec4 wb) {
  vec3 pa = vec3(0.0), pb = vec3(0.0);
  vec4 va = vec4(0.0), vb = vec4(0.0);
  float za = 0.0, zb = 0.0;
  for (int k = 0; k < 4; ++k) {
    pa += wa[k] * P[k]; pb += wb[k] * P[k];
    va += wa[k] * V[k]; vb += wb[k] * V[k];
    za += wa[k] * Z[k]; zb += wb[k] * Z[k];
  }
  float thickness = distance(pa, pb);
  if (za <= zb) emit(slot, s, za, va, vb, thickness, 0u);
  else emit(slot, s, zb, vb, va, thickness, 0u);
}

// Screen-space weights mu of a point on a triangle or segment become 3-D
// weights: lambda_k proportional to mu_k / z_k under perspective.
vec4 perspectiveWeights(vec4 mu) {
  if (kPerspective == 0) return mu;
  vec4 l = mu / vec4(Z[0], Z[1], Z[2], Z[3]);
  return l / (l.x + l.y + l.z + l.w);
}

// Into how many equal parts the simple-tet fragments cut the segment
// (kPartsShift): no segment through the tet is longer than its longest edge,
// and tau along it peaks at a corner or, with tf=post, at the breakpoint
// (the lines are the table's on both sides), so their product over the parts
// bounds every piece's optical depth by kSmallDepth.
int partsOf(float sMin, float sMax) {
  float diameter = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) diameter = max(diameter, distance(P[i], P[j]));
  float tauMax = max(max(V[0].a, V[1].a), max(V[2].a, V[3].a));
  if (kTfPre == 0)
    tauMax = max(max(belowValue.a + (sMin - breakpoint) * belowSlope.a, belowValue.a),
                 max(aboveValue.a, aboveValue.a + (sMax - breakpoint) * aboveSlope.a));
  return clamp(int(ceil(diameter * tauMax / kSmallDepth)), 1, kMaxParts);
}

const int kOthers[12] = int[](1, 2, 3, 0, 2, 3, 0, 1, 3, 0, 1, 2);
const int kPairs[12] = int[](0, 1, 2, 3, 0, 2, 1, 3, 0, 3, 1, 2);

void main() {
  uint gid = gl_GlobalInvocationID.x;
  if (gid >= cam.counts.y) return;
  base = kSlots * gid;
  tetIndex = order[cam.counts.x + gid];
  Tet t = loadTet(tetIndex);

  // (vk/pt_renderer.cpp orders no tet lying wholly before near or beyond far.)
  int behindNear = 0;
  for (int k = 0; k < 4; ++k) {
    P[k] = t.p[k].xyz;
    Z[k] = dot(P[k], -cam.w.xyz);
    behindNear += Z[k] < cam.depthRange.x ? 1 : 0;
    V[k] = kTfPre != 0 ? tfLookup(t.p[k].w) : vec4(t.p[k].w, 0.0, 0.0, 0.0);
  }
  vec4 s = vec4(t.p[0].w, t.p[1].w, t.p[2].w, t.p[3].w);
  // Every scalar along a ray through the tet lies within its corner scalars:
  // when no table point does, the fragments integrate one piece each.
  float sMin = min(min(s.x, s.y), min(s.z, s.w)), sMax = max(max(s.x, s.y), max(s.z, s.w));
  // The distinct breakpoints (table points, a discontinuity counting once)
  // within them: the first at index `first`, the last point at it `last`.
  int breakpoints = 0, first = -1, last = -1;
  for (int i = 0; i < int(cam.counts.z); ++i) {
    if (tfS(i) < sMin || tfS(i) > sMax) continue;
    if (breakpoints == 0 || tfS(i) != tfS(last)) breakpoints++, first = i;
    last = i;
  }
  tetSplits = breakpoints > 0 ? kFlagSplits : 0u;
  if (kAffineRegions && breakpoints == 0) {
    // One region: both lines are its line.
    breakpoint = sMin;
    tfRegionLine(tfRegion(0.5 * (sMin + sMax)), breakpoint, belowValue, belowSlope);
    aboveValue = belowValue;
    aboveSlope = belowSlope;
  } else if (kAffineRegions && breakpoints == 1) {
    breakpoint = tfS(first);
    tfRegionLine(first - 1, breakpoint, belowValue, belowSlope);
    tfRegionLine(last, breakpoint, aboveValue, aboveSlope);
    tetSplits |= kFlagBreakpoint;
  }
  if (kAffineRegions) lines[gid] = TetLines(belowValue, belowSlope, aboveValue, aboveSlope);
  if (kPartsByDepth && (kTfPre != 0 || breakpoints <= 1)) tetSplits |= uint(partsOf(sMin, sMax) - 1) << kPartsShift;
  if (behindNear > 0) {
    // Crossing the near plane: cover the viewport; the fragment stage clips the
    // ray segment to [near, far] (VTK drops such cells). Two of the four fan
    // triangles have zero area.
    vec2 c[4] = vec2[](vec2(0.0), vec2(cam.viewport.x, 0.0), cam.viewport.xy, vec2(0.0, cam.viewport.y));
    for (uint i = 0u; i < kSlots; ++i)
      writeVertex(i, vec4(2.0 * c[i % 4u] / cam.viewport.xy - 1.0, 0.5, 1.0), vec4(0.0), vec4(0.0),
                  vec4(0.0, uintBitsToFloat(tetIndex), uintBitsToFloat(kFlagClipped | tetSplits), breakpoint));
    return;
  }
  for (int k = 0; k < 4; ++k) S[k] = screenOf(P[k], Z[k]);

  // Class 1: a corner inside (or on) the triangle of the other three. The
  // corner that is deepest inside wins, so rounding never leaves a tet
  // unclassified; otherwise class 2 with the best-crossing pair of edges.
  int inner = -1;
  float innerDepth = -1e30;
  vec4 innerMu = vec4(0.0);
  for (int i = 0; i < 4; ++i) {
    int a = kOthers[3 * i], b = kOthers[3 * i + 1], c = kOthers[3 * i + 2];
    float area = cross2(S[b] - S[a], S[c] - S[a]);
    if (abs(area) <= 1e-12 * (1.0 + dot(S[b] - S[a], S[b] - S[a]) + dot(S[c] - S[a], S[c] - S[a]))) continue;
    float mb = cross2(S[i] - S[a], S[c] - S[a]) / area;
    float mc = cross2(S[b] - S[a], S[i] - S[a]) / area;
    float ma = 1.0 - mb - mc;
    float depthInside = min(ma, min(mb, mc));
    if (depthInside > innerDepth) {
      innerDepth = depthInside;
      inner = i;
      innerMu = vec4(0.0);
      innerMu[a] = ma; innerMu[b] = mb; innerMu[c] = mc;
    }
  }
  if (inner >= 0 && innerDepth >= -1e-6) {
    int i = inner, a = kOthers[3 * i], b = kOthers[3 * i + 1], c = kOthers[3 * i + 2];
    vec4 corner = vec4(0.0);
    corner[i] = 1.0;
    dilateHull(int[](a, b, c, c), 3);
    if (kInterpolated) emitThick(0u, S[i], corner, perspectiveWeights(max(innerMu, 0.0) / dot(max(innerMu, 0.0), vec4(1.0))));
    emitCorner(1u, a); emitCorner(2u, b); emitCorner(3u, c);
    emitCorner(4u, a);  // the fourth triangle has zero area
    return;
  }
  // Class 2: the two edges whose projections cross (the hull is a
  // quadrilateral with those edges as diagonals).
  int best = -1;
  float bestMargin = -1e30, bestMu = 0.0, bestNu = 0.0;
  for (int p = 0; p < 3; ++p) {
    int a = kPairs[4 * p], b = kPairs[4 * p + 1], c = kPairs[4 * p + 2], d = kPairs[4 * p + 3];
    vec2 e1 = S[b] - S[a], e2 = S[d] - S[c];
    float den = cross2(e1, e2);
    if (den == 0.0) continue;
    float mu = cross2(S[c] - S[a], e2) / den;
    float nu = cross2(S[c] - S[a], e1) / den;
    float margin = min(min(mu, 1.0 - mu), min(nu, 1.0 - nu));
    if (margin > bestMargin) bestMargin = margin, best = p, bestMu = mu, bestNu = nu;
  }
  if (best >= 0) {
    int a = kPairs[4 * best], b = kPairs[4 * best + 1], c = kPairs[4 * best + 2], d = kPairs[4 * best + 3];
    float mu = clamp(bestMu, 0.0, 1.0), nu = clamp(bestNu, 0.0, 1.0);
    vec4 m1 = vec4(0.0), m2 = vec4(0.0);
    m1[a] = 1.0 - mu; m1[b] = mu;
    m2[c] = 1.0 - nu; m2[d] = nu;
    int ring[4] = int[](a, c, b, d);
    dilateHull(ring, 4);
    if (kInterpolated) emitThick(0u, S[a] + mu * (S[b] - S[a]), perspectiveWeights(m1), perspectiveWeights(m2));
    for (int r = 0; r < 4; ++r) emitCorner(uint(r) + 1u, ring[r]);
    return;
  }
  // Otherwise the projection has no area (all corners on a line): nothing to draw.
  cull(0u);
}
