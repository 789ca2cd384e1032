// Shared declarations of the projected-tetrahedra stages (tet_project.comp,
// pt.vert, pt.frag): the descriptor set, the push constants and the
// transfer-function table, plus the segment integration that splits at the
// table's breakpoints exactly as the CPU integrator does.
#include "optics.glsl"

// One tetrahedron: corners relative to the eye (xyz) with their scalars (w),
// and what pt.frag intersects a pixel's ray with (vk/pt_renderer.cpp's
// orientedFacePlanes: face k opposite corner k, positive inside, the same
// plane up to sign in the tet across the face). With kOrthographicRays
// (orthographicRayTet) ray[0..2] give the depth where the ray through (px, py)
// crosses face k, ray[0][k] px + ray[1][k] py + ray[2][k], ray[3][k] is 1
// where the ray enters the tet there, 0 where it leaves and 2 where the face is
// parallel to the rays (ray[0..2] then give the face plane's value at the
// ray), and the scalar at depth t is dot(ray[4].xyz, (px, py, 1)) + ray[4].w t.
// With kPerspectiveRays (perspectiveRayTet) the ray from the eye along
// D = -f w + x u + y v (unnormalised, affine in the pixel) reads face k's
// plane as ray[3][k] + t n_k.D, n_k.D = ray[0][k] px + ray[1][k] py +
// ray[2][k], and the scalar as ray[4].w + t dot(ray[4].xyz, (px, py, 1)).
// Otherwise (tf=pre) ray[k] is face k's plane P_k(q) = dot(ray[k].xyz, q) + ray[k].w and
// ray[4][k] = 1 / P_k(corner k), so that P_k(q) ray[4][k] is q's barycentric
// coordinate.
struct Tet {
  vec4 p[4];
  vec4 ray[5];
};

// What the classification writes per emitted vertex (vertex pulling).
struct PtVertex {
  vec4 pos;    // clip position
  vec4 front;  // front value: scalar in .x (tf=post), rgb+tau (tf=pre), or gouraud rgb+alpha
  vec4 back;
  vec4 misc;   // thickness, tet index (bits), flags (bits), breakpoint s* (kAffineRegions)
};

// kAffineRegions, per drawn tet (not per vertex): the table below and above
// its breakpoint s* as lines, c(s) = value + (s - s*) slope.
struct TetLines {
  vec4 belowValue, belowSlope, aboveValue, aboveSlope;
};
const uint kSlots = 5u;  // vertices per tet; vk/pt_renderer.cpp's index buffer makes the triangles

const uint kFlagClipped = 1u;  // the tet crosses the near plane: drawn as a full-viewport quad
const uint kFlagSplits = 2u;   // a transfer-function point lies within the tet's corner scalars
const uint kFlagBreakpoint = 4u;  // exactly one breakpoint s* lies there (a discontinuity counts once)
// kOrthographicRays: pt.vert packs each face's kind (Tet.ray[3]: 1 enters,
// 0 leaves, 2 parallel) into the flags, two bits per face from this bit on,
// so that the fragments read one flat vec4 less (lavapipe sets up every
// fragment input for every triangle).
const uint kFaceKindShift = 8u;
// kSimpleTets: the fragments integrate the segment in this many equal parts
// (minus one, two bits from kPartsShift; tet_project.comp), so that no piece
// is optically deeper than kSmallDepth, where thinPiece is exact to float
// precision; vk/pt_renderer.cpp's SimpleTetTest sends a tet needing more
// than kMaxParts to the other pipeline.
const uint kPartsShift = 16u;
const int kMaxParts = 4;
// A ray lying in a face belongs to one of the two tets that share it: the
// one whose side of the face has a normal (seen orthographically, an image
// gradient; in perspective, n.D's pixel coefficients, kPerspectiveRays) whose
// first nonzero component is positive. The two hold the same
// plane negated (vk/pt_renderer.cpp's orientedFacePlanes), so exactly one
// does. pt.vert decides it per face, once per tet, and sets these four bits
// for the faces whose ties are the neighbour's.
const uint kFaceTieShift = 18u;

// The tets as a texel buffer, nine texels each (vk/pt_renderer.cpp's
// kTetTexels and kBindingTypes: lavapipe fetches a texel per lane in one
// load, a storage buffer float by float).
layout(set = 0, binding = 0) uniform samplerBuffer tetTexels;
Tet loadTet(uint i) {
  int first = 9 * int(i);
  Tet t;
  for (int k = 0; k < 4; ++k) t.p[k] = texelFetch(tetTexels, first + k);
  for (int k = 0; k < 5; ++k) t.ray[k] = texelFetch(tetTexels, first + 4 + k);
  return t;
}
layout(std430, set = 0, binding = 3) buffer Lines { TetLines lines[]; };  // per slot of the chunk
// The integration table: Psi (psi:N, N x N) or pre-integrated (preint:N, preint.glsl).
layout(std430, set = 0, binding = 5) readonly buffer PsiTable { float psiTable[]; };

#include "preint.glsl"

layout(push_constant) uniform Camera {
  vec4 u, v, w;      // camera frame (w toward the eye)
  vec4 window;       // left, right, bottom, top on the view plane
  vec4 viewport;     // width, height, pixel shift x, y (sample point convention)
  vec4 depthRange;   // near, far, view plane distance, 0
  uvec4 counts;      // first tet of the chunk, tets in the chunk, TF points, 0
} cam;

// Settings (vk/pt_renderer.cpp sets them from the approximation settings).
layout(constant_id = 0) const int kIntegration = 0;  // 0 exact, 1 psi, 2 preint, 3 average, 4 gouraud
layout(constant_id = 1) const int kTfPre = 0;
layout(constant_id = 2) const int kInterpScreen = 0;
layout(constant_id = 3) const int kOpacityLinear = 0;
layout(constant_id = 4) const int kModel = 0;
layout(constant_id = 5) const int kGlow = 0;
layout(constant_id = 6) const int kPsiSize = 2;
layout(constant_id = 7) const int kQuantize = 0;    // 8-bit vertex colours (preset=vtk)
layout(constant_id = 8) const float kTauMax = 1.0;  // largest tau of the table, for 8-bit attenuation
// The pipeline for simple tets (vk/pt_renderer.cpp decides which, per tet):
// not crossing the near plane, at most one breakpoint within the corner
// scalars (kAffineRegions), and, for absorption_emission, thin enough that
// at most kMaxParts parts leave no piece deeper than kSmallDepth (optics.glsl's
// thinPiece). On lavapipe a fragment shader runs every branch it contains,
// taken or not, so these tets get a shader without the others' code: pt.frag
// compiled with VKVR_SIMPLE_TETS (shaders/CMakeLists.txt), whose SPIR-V does
// not even hold that code, since lavapipe's compile time grows with all the
// code a shader reaches before the constants prune it.
#ifdef VKVR_SIMPLE_TETS
const int kSimpleTets = 1;
#else
const int kSimpleTets = 0;
#endif
// The projection (a constant, not a push constant: lavapipe would run both
// sides of every test of it in each fragment).
layout(constant_id = 9) const int kPerspective = 0;
// The transfer-function table, (s,0,0,0),(r,g,b,tau) per point, as a uniform
// buffer: lavapipe loads a storage buffer lane by lane, a uniform buffer with
// one gather (or, at an index alike in all lanes, one load).
layout(constant_id = 10) const int kTfEntries = 2;
layout(std140, set = 0, binding = 4) uniform TransferTable { vec4 tf[kTfEntries]; };
// Orthographic rays are parallel: where a pixel's ray crosses a tet's faces is
// affine in the pixel, so the fragments evaluate precomputed planes instead of
// intersecting (tf=pre interpolates corner colours and keeps the barycentric
// planes).
const bool kOrthographicRays = kPerspective == 0 && kTfPre == 0;
// In perspective the rays leave the eye along a direction affine in the
// pixel, so the face planes and the scalar along a ray are affine in it too.
const bool kPerspectiveRays = kPerspective != 0 && kTfPre == 0;

// Where pt.frag interpolates per-vertex values (interp=screen, gouraud), the
// Shirley-Tuchman triangles fan from the thick vertex, slot 0; otherwise the
// hull alone is drawn, from slot 1 (vk/pt_renderer.cpp's kFanIndices and
// kHullIndices). A triangle's flat values are its first vertex's, which is
// that slot in every triangle of the tet: only it carries them.
const bool kInterpolated = kInterpScreen != 0 || kIntegration == 4;
const uint kHullProvokingSlot = 1u;
bool isProvokingSlot(uint slot) { return kInterpolated ? slot == 0u : slot == kHullProvokingSlot; }

// tf=post, where the fragment stage would look the table up at the front and
// back scalars: colour and tau are affine in the scalar within each region of
// the table, so for a tet whose corner scalars hold at most one breakpoint s*
// tet_project.comp hands the fragments the lines below and above s* (flat),
// and the simple-tet pipeline integrates one or two pieces without touching
// the table; the other pipeline walks it. preint:N indexes its own table;
// preset=vtk rounds each lookup to 8 bits, which no line reproduces.
const bool kAffineRegions = kTfPre == 0 && kQuantize == 0 && kIntegration != 2 && kIntegration != 4;

float tfS(int i) { return tf[2 * i].x; }
vec4 tfValue(int i) { return tf[2 * i + 1]; }

// The table's value in region k: k = -1 below the first point, k = n-1 above
// the last, otherwise linear between points k and k+1 (two points with equal s
// are a discontinuity: their zero-width region is never asked for).
vec4 tfInRegion(int k, float s) {
  int n = int(cam.counts.z);
  if (k < 0) return tfValue(0);
  if (k >= n - 1) return tfValue(n - 1);
  float s0 = tfS(k), s1 = tfS(k + 1);
  return mix(tfValue(k), tfValue(k + 1), clamp((s - s0) / (s1 - s0), 0.0, 1.0));
}
int tfRegion(float s) {
  int n = int(cam.counts.z);
  int k = -1;
  for (int i = 0; i < n; ++i)
    if (s >= tfS(i)) k = i;
  return k;  // the largest k with s_k <= s, so a zero-width region is never chosen
}
vec4 tfLookup(float s) {
  vec4 c = tfInRegion(tfRegion(s), s);
  if (kQuantize != 0) {
    c.rgb = round(clamp(c.rgb, 0.0, 1.0) * 255.0) / 255.0;
    c.a = round(clamp(c.a / kTauMax, 0.0, 1.0) * 255.0) / 255.0 * kTauMax;
  }
  return c;
}

float psiFromTable(float a, float b) {
  // gamma = x/(1+x) maps optical depth [0, inf) onto [0, 1) (Moreland 2004).
  float n1 = float(kPsiSize - 1);
  vec2 g = vec2(a / (1.0 + a), b / (1.0 + b)) * n1;
  vec2 i0 = min(floor(g), vec2(n1 - 1.0));
  vec2 f = g - i0;
  int r = int(i0.x), c = int(i0.y);
  float p00 = psiTable[r * kPsiSize + c], p01 = psiTable[r * kPsiSize + c + 1];
  float p10 = psiTable[(r + 1) * kPsiSize + c], p11 = psiTable[(r + 1) * kPsiSize + c + 1];
  return mix(mix(p00, p01, f.y), mix(p10, p11, f.y), f.x);
}

#ifdef VKVR_SHADED
// The lit pipelines (pt.frag and pt.vert compiled with VKVR_SHADED,
// shaders/CMakeLists.txt; unlit specs keep the shaders without this code).
#define VKVR_LIGHTING_BINDING 7
#include "shading.glsl"
// This fragment's lighting factors D and S (shading.glsl), set by pt.frag's
// main: constant along its segment, since the tet's normal is constant and
// every light shines from one direction (point lights: from the tet's
// centroid, point_light=centroid; otherwise refused). Unlit
// (gradient_floor): D = 1, S = 0, and the colours pass unchanged.
vec3 shadeD = vec3(1.0), shadeS = vec3(0.0);
// An integrated segment's light lit by constant factors: the glow
// g D + tau S gives D times the unshaded emission plus S times the integral
// of tau exp(-int tau), 1 - T (under absorption_emission; vk/pt/pt_renderer.cpp
// refuses preint:N and gouraud, which use this, under the other models).
vec4 shadeIntegrated(vec4 r) { return vec4(shadeD * r.rgb + shadeS * (1.0 - r.a), r.a); }
#endif

// One piece with the configured Psi (closed form or table) and opacity model.
vec4 piece(float L, float tauF, float tauB, vec3 cF, vec3 cB) {
  vec4 r;
#ifdef VKVR_SHADED
  // The shaded glow folded into the colours at both ends, as the CPU
  // integrator does (shadedColor): linear in colour and tau, so the piece
  // stays linear and its integral exact.
  cF = shadedColor(cF, tauF, shadeD, shadeS, kGlow);
  cB = shadedColor(cB, tauB, shadeD, shadeS, kGlow);
#endif
  if (kIntegration == 1 && kModel == kAbsorptionEmission && kGlow == kGlowWilliamsMax) {
    float a = tauB * L, b = tauF * L;
    float T = exp(-0.5 * (a + b));
    float P = psiFromTable(a, b);
    r = vec4(cF * (1.0 - P) + cB * (P - T), T);
#ifdef VKVR_SIMPLE_TETS
  } else if (kModel == kAbsorptionEmission) {
    r = thinPiece(L, tauF, tauB, cF, cB, kGlow);
#endif
  } else {
    r = integratePiece(L, tauF, tauB, cF, cB, kModel, kGlow);
  }
  if (kOpacityLinear != 0 && kModel != kEmissionOnly) {
    // alpha = min(tau l, 1) instead of 1 - exp(-tau l); emission rescaled so a
    // homogeneous piece still emits colour * alpha.
    float x = 0.5 * L * (tauF + tauB);
    float alpha = min(x, 1.0);
    float expAlpha = 1.0 - r.a;
    float scale = x < 1e-3 ? alpha * (1.0 + 0.5 * x) / max(x, 1e-30) : alpha / expAlpha;
    if (x <= 0.0) scale = 1.0;
    r = vec4(r.rgb * scale, 1.0 - alpha);
  }
  return r;
}

// Back-to-front composite of a later (nearer) piece over what lies behind it.
vec4 over(vec4 nearer, vec4 behind) { return vec4(nearer.rgb + nearer.a * behind.rgb, nearer.a * behind.a); }

// The nearest breakpoint strictly between cur and sf, or sf.
float nextBreakpoint(float cur, float sf) {
  bool up = sf > cur;  // scalar increases from the back toward the front
  float next = sf;
  for (int i = 0; i < int(cam.counts.z); ++i) {
    float bp = tfS(i);
    if (up ? (bp > cur && bp < next) : (bp < cur && bp > next)) next = bp;
  }
  return next;
}

// Region k of the table as the line c(s) = value + (s - origin) slope.
void tfRegionLine(int k, float origin, out vec4 value, out vec4 slope) {
  int n = int(cam.counts.z);
  value = tfInRegion(k, origin);
  slope = k < 0 || k >= n - 1 ? vec4(0.0) : (tfValue(k + 1) - tfValue(k)) / (tfS(k + 1) - tfS(k));
}

// The segment of length L with front/back values (scalars for tf=post, rgb+tau
// for tf=pre or when colours says so): vec4(emitted, transmittance).
// splits = false promises that no table point lies within the scalars of the
// segment (kFlagSplits). Gouraud reaches here only for tets crossing the near
// plane, integrated as average. Every piece goes through the one call of
// piece() below: lavapipe inlines a function at each call before it prunes
// what the constants rule out, so each call would cost its compile time.
vec4 integrateSegment(float L, vec4 vf, vec4 vb, bool splits, bool colours) {
  if (!(L > 0.0)) return vec4(0.0, 0.0, 0.0, 1.0);
  if (kIntegration == 2) {  // tf=post only (pt_renderer.cpp)
#ifdef VKVR_SHADED
    return shadeIntegrated(preintLookup(vf.x, vb.x, L));
#else
    return preintLookup(vf.x, vb.x, L);
#endif
  }
  colours = colours || kTfPre != 0;
  bool average = kIntegration >= 3;  // average or gouraud: constant tau and colour, the front/back means
  float sf = vf.x, sb = vb.x;
  // tf=post, exact or psi: split at every breakpoint between the back and the
  // front scalar, so that tau and colour are linear on each piece. Most tets
  // (three in four on SPX) hold no table point: one piece, no walk of the
  // breakpoints (on lavapipe the walk cost more than the integral).
  bool walk = !average && !colours && sf != sb && splits;
  float cur = sb, next = walk ? nextBreakpoint(sb, sf) : sf;
  vec4 acc = vec4(0.0, 0.0, 0.0, 1.0);
  for (int j = 0; j <= int(cam.counts.z); ++j) {
    float len = L;
    vec4 cf, cb;
    if (average) {
      cf = cb = 0.5 * (colours ? vf + vb : tfLookup(vf.x) + tfLookup(vb.x));
    } else if (colours) {
      cf = vf;
      cb = vb;
    } else if (sf == sb) {
      cf = cb = tfLookup(sf);
    } else {  // the piece between scalars cur (back) and next (front), in one region of the table
      int k = tfRegion(0.5 * (cur + next));
      cb = tfInRegion(k, cur);
      cf = tfInRegion(k, next);
      len = L * abs(next - cur) / abs(sf - sb);
    }
    acc = over(piece(len, cf.a, cb.a, cf.rgb, cb.rgb), acc);
    if (!walk || next == sf) break;
    cur = next;
    next = nextBreakpoint(cur, sf);
  }
  return acc;
}
