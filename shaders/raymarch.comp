#version 450
// The ray marcher (renderer/vk/raymarch): one invocation per pixel casts the
// spec's ray (camera conventions of renderer/camera) through a regular or
// rectilinear lattice held in a 3-D image and composites front to back over
// the background already in the framebuffer. The march runs in the lattice's
// space S: index space for a regular grid (samples at integer points), lattice
// coordinates for a rectilinear one (cells bounded by coordTexels); the ray
// parameter t is world distance from the ray's origin, so steps and segment
// lengths are world lengths whatever the lattice's spacing and placement.
//   step=cells: the cells along the ray (3-D DDA), each integrated exactly
//   (trilinear_cell.glsl). step=D: fixed steps, each a homogeneous piece
//   (riemann, trapezoid) or a pre-integrated one (preint:N).
// Lit specs compile it with VKVR_SHADED (raymarch_shaded.comp): the glow
// shaded as raymarch_shading.glsl says, at every Gauss node of a cell or at
// every fixed step's sample.
// The framebuffer texel is (light reaching the eye, transmittance).
#extension GL_GOOGLE_include_directive : require

layout(local_size_x = 8, local_size_y = 8) in;

layout(constant_id = 0) const bool kCells = true;          // step=cells, else fixed steps
layout(constant_id = 1) const bool kViewPlanes = false;    // origin=view_planes
layout(constant_id = 2) const bool kJitter = false;        // jitter=white|blue
layout(constant_id = 3) const int kIntegration = 0;        // 0 riemann, 1 trapezoid, 2 preint
layout(constant_id = 4) const bool kOpacityLinear = false; // opacity=linear
layout(constant_id = 5) const bool kCorrection = true;     // correction=on
layout(constant_id = 6) const int kFilter = 0;             // 0 trilinear, 1 hardware, 2 nearest
layout(constant_id = 7) const bool kRectilinear = false;
layout(constant_id = 8) const bool kPerspective = false;
layout(constant_id = 9) const int kModel = 0;              // optics.glsl's kAbsorptionEmission, ...
layout(constant_id = 10) const int kGlow = 0;
layout(constant_id = 11) const bool kUniformTable = false; // tf_table=N
layout(constant_id = 12) const bool kEarlyTermination = false;
layout(constant_id = 13) const bool kVolumeInBuffer = false;   // the scalar fetched from volumeTexels, not volume
layout(constant_id = 14) const bool kSkipEmpty = false;        // fixed steps skip bricks where the table is zero
layout(constant_id = 15) const int kGradient = 0;              // VKVR_SHADED: 0 analytic, 1 central, 2 sobel
layout(constant_id = 16) const bool kPerVoxel = false;         // VKVR_SHADED: shading=per_voxel

const int kRiemann = 0, kTrapezoid = 1, kPreIntegrated = 2;
const int kTrilinear = 0, kHardware = 1, kNearest = 2;

layout(binding = 0) uniform sampler3D volume;  // the scalar, decoded s = decode.x + decode.y * stored
layout(binding = 1, rgba32f) uniform image2D framebuffer;
layout(binding = 2) uniform samplerBuffer transferTexels;  // raymarch_tf.glsl
layout(binding = 3) uniform samplerBuffer jitterTexels;    // the N x N tile, row by row, offsets in [0, 1)
layout(binding = 4) uniform samplerBuffer coordTexels;     // rectilinear: each axis's coordinates
layout(std140, binding = 5) uniform Frame {
  vec4 eye;          // the eye in S
  vec4 camU, camV, camW;  // the camera's world basis u, v, w mapped into S (linear part)
  vec4 window;       // left, right, bottom, top on the view plane
  vec4 viewport;     // W, H, and the sample point's offset in the pixel (x, y)
  vec4 depthRange;   // near, far, view_plane_distance
  vec4 boxLo, boxHi; // the lattice's extent in S
  ivec4 dims;        // samples per axis; w: transfer-function points
  ivec4 coordStart;  // rectilinear: where each axis starts in coordTexels; w: the jitter tile's N
  vec4 decode;       // s = x + y * texel; z, w: kUniformTable's first point and spacing
  vec4 march;        // x: step (along the ray, or between view planes); y: opacity unit u; z: early termination A; w: preint table's step length
  vec4 empty;        // x: the table is zero (no extinction, no glow) for s <= x, y: and for s >= y
  vec4 preint;       // sMin, sMax, N of the pre-integration table
  ivec4 loopProbe;   // x: 2, a loop bound the compiler cannot know (main's end)
  ivec4 bricks;      // kSkipEmpty: bricks per axis; w: cells per brick edge
  vec4 gradX, gradY, gradZ;  // VKVR_SHADED: a gradient in S to the world (the columns of (dS/dworld)^T)
  vec4 posX, posY, posZ;     // VKVR_SHADED: an offset in S to the world (the columns of dworld/dS)
  vec4 shade;                // VKVR_SHADED: x: gradient_floor (world units)
} frame;
layout(std430, binding = 6) buffer Counters { uint samples; uint cells; uint cutShort; uint skipped; } counters;
layout(binding = 7) uniform samplerBuffer preintTexels;    // N x N (emitted rgb, transmittance), front fastest
layout(binding = 8) uniform samplerBuffer volumeTexels;    // the scalar, i fastest (lattice_storage.h)
layout(binding = 9) uniform samplerBuffer brickTexels;     // each brick's (min, max) scalar, widened by the storage's rounding
#ifdef VKVR_OBJECTS
// Specs with objects (raymarch_objects.comp): the opaque meshes are in the
// framebuffer already (vk/object_pass.h, transmittance 0), and each pixel's
// nearest hit's ray parameter in hitImage (3e38: none); the ray ends there.
// Isosurfaces of the marched field are crossed per cell piece
// (raymarch_objects.glsl; fixed steps: the pieces each step spans, or with
// last_sample at the samples, as VTK does).
layout(constant_id = 17) const bool kLastSample = false;  // surface_step=last_sample
layout(set = 1, binding = 0, r32f) uniform readonly image2D hitImage;
// The hit's t is the rasterizer's float interpolation: a sample or cell
// boundary within this fraction of t past it lies on the surface.
const float kOnSurface = 1e-5;
#endif

#include "optics.glsl"
#include "raymarch_tf.glsl"

// --- the lattice -----------------------------------------------------------

float boundary(int axis, int i) {
  return kRectilinear ? texelFetch(coordTexels, frame.coordStart[axis] + i).x : float(i);
}

// The cell of S-coordinate x along an axis: the last boundary <= x, within [0, n - 2].
int cellOf(int axis, float x) {
  int n = frame.dims[axis];
  if (!kRectilinear) return clamp(int(floor(x)), 0, n - 2);
  int lo = 0, hi = n - 2;
  while (lo < hi) {
    int mid = (lo + hi + 1) / 2;
    if (boundary(axis, mid) <= x) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

float decoded(float stored) { return frame.decode.x + frame.decode.y * stored; }
float texel(ivec3 i) {
  return kVolumeInBuffer ? texelFetch(volumeTexels, i.x + frame.dims.x * (i.y + frame.dims.y * i.z)).r
                         : texelFetch(volume, i, 0).r;
}
// The stored texels of the cell at i and its seven neighbours up the axes.
float[8] cellTexels(ivec3 i) {
  if (kVolumeInBuffer) {  // one index, then offsets
    int dx = frame.dims.x, dxy = dx * frame.dims.y, b = i.x + dx * i.y + dxy * i.z;
    return float[](texelFetch(volumeTexels, b).r, texelFetch(volumeTexels, b + 1).r, texelFetch(volumeTexels, b + dx).r,
                   texelFetch(volumeTexels, b + dx + 1).r, texelFetch(volumeTexels, b + dxy).r,
                   texelFetch(volumeTexels, b + dxy + 1).r, texelFetch(volumeTexels, b + dxy + dx).r,
                   texelFetch(volumeTexels, b + dxy + dx + 1).r);
  }
  float v[8];
  for (int k = 0; k < 8; ++k) v[k] = texelFetch(volume, i + ivec3(k & 1, (k >> 1) & 1, k >> 2), 0).r;
  return v;
}
float sampleAt(ivec3 i) { return decoded(texel(i)); }

// The index-space position of S-point p (equal for a regular lattice; per
// axis through the coordinates for a rectilinear one), clamped to the lattice.
vec3 indexOf(vec3 p) {
  vec3 f;
  for (int a = 0; a < 3; ++a) {
    int n = frame.dims[a];
    float x = clamp(p[a], frame.boxLo[a], frame.boxHi[a]);
    if (kRectilinear) {
      int i = cellOf(a, x);
      float b0 = boundary(a, i), b1 = boundary(a, i + 1);
      f[a] = float(i) + (x - b0) / (b1 - b0);
    } else {
      f[a] = x;
    }
  }
  return f;
}

// The scalar at S-point p, as filter says.
float fieldAt(vec3 p) {
  vec3 f = indexOf(p);
  if (kFilter == kHardware) return decoded(texture(volume, (f + 0.5) / vec3(frame.dims.xyz)).r);
  if (kFilter == kNearest) return sampleAt(ivec3(floor(f + 0.5)));
  // The stored texels interpolated, then decoded once (the decoding is affine).
  ivec3 i = min(ivec3(floor(f)), frame.dims.xyz - 2);
  vec3 w = f - vec3(i);
  float v[8] = cellTexels(i);
  float c00 = mix(v[0], v[1], w.x), c10 = mix(v[2], v[3], w.x), c01 = mix(v[4], v[5], w.x), c11 = mix(v[6], v[7], w.x);
  return decoded(mix(mix(c00, c10, w.y), mix(c01, c11, w.y), w.z));
}

// The cells along the ray from t (a 3-D DDA): step=cells walks them; fixed
// steps with isosurfaces search the cells each step spans.
struct CellWalk {
  ivec3 cell;
  vec3 tNext;  // where the ray leaves the cell across each axis
  ivec3 stepDir;
};
CellWalk cellWalk(vec3 origin, vec3 dir, float t) {
  CellWalk w;
  vec3 p0 = origin + t * dir;
  for (int a = 0; a < 3; ++a) {
    w.cell[a] = cellOf(a, p0[a]);
    w.stepDir[a] = dir[a] > 0.0 ? 1 : -1;
    w.tNext[a] = dir[a] != 0.0 ? (boundary(a, w.cell[a] + (dir[a] > 0.0 ? 1 : 0)) - origin[a]) / dir[a] : 1e30;
  }
  return w;
}
float walkExit(CellWalk w) { return min(w.tNext.x, min(w.tNext.y, w.tNext.z)); }
// Into the next cell, the ray leaving this one at tn; false where it leaves the lattice.
bool walkOn(inout CellWalk w, vec3 origin, vec3 dir, float tn) {
  int axis = w.tNext.x == tn ? 0 : w.tNext.y == tn ? 1 : 2;
  w.cell[axis] += w.stepDir[axis];
  if (w.cell[axis] < 0 || w.cell[axis] > frame.dims[axis] - 2) return false;
  w.tNext[axis] = (boundary(axis, w.cell[axis] + (w.stepDir[axis] > 0 ? 1 : 0)) - origin[axis]) / dir[axis];
  return true;
}

// The ray's piece from t to te in a cell: the cell's corner scalars and
// their range, its low corner and size in S, the piece's ends in cell coordinates.
struct CellSpan {
  float v[8];
  float vMin, vMax;
  vec3 lo, size, a, b;
};
CellSpan cellSpan(ivec3 cell, vec3 origin, vec3 dir, float t, float te) {
  CellSpan c;
  c.lo = vec3(boundary(0, cell.x), boundary(1, cell.y), boundary(2, cell.z));
  c.size = vec3(boundary(0, cell.x + 1), boundary(1, cell.y + 1), boundary(2, cell.z + 1)) - c.lo;
  c.a = clamp((origin + t * dir - c.lo) / c.size, 0.0, 1.0);
  c.b = clamp((origin + te * dir - c.lo) / c.size, 0.0, 1.0);
  c.vMin = 1e30;
  c.vMax = -1e30;
  for (int k = 0; k < 8; ++k) {
    c.v[k] = sampleAt(cell + ivec3(k & 1, (k >> 1) & 1, k >> 2));
    c.vMin = min(c.vMin, c.v[k]);
    c.vMax = max(c.vMax, c.v[k]);
  }
  return c;
}

#if defined(VKVR_SHADED) || defined(VKVR_OBJECTS)
#define VKVR_LIGHTING_BINDING 10
#include "shading.glsl"

vec3 gToEye;  // the ray's unit vector toward the eye, in the world (constant along a ray)

vec3 worldGradient(vec3 gS) { return gS.x * frame.gradX.xyz + gS.y * frame.gradY.xyz + gS.z * frame.gradZ.xyz; }
// An S-point relative to the eye, in the world (the lighting table's point lights are so).
vec3 worldFromEye(vec3 p) {
  vec3 d = p - frame.eye.xyz;
  return d.x * frame.posX.xyz + d.y * frame.posY.xyz + d.z * frame.posZ.xyz;
}

// The trilinear interpolant's gradient in S at cell coordinates u of the cell
// with corners f and size (in S).
vec3 cellGradient(float f[8], vec3 size, vec3 u) {
  vec3 w = 1.0 - u;
  float gx = w.z * (w.y * (f[1] - f[0]) + u.y * (f[3] - f[2])) + u.z * (w.y * (f[5] - f[4]) + u.y * (f[7] - f[6]));
  float gy = w.z * (w.x * (f[2] - f[0]) + u.x * (f[3] - f[1])) + u.z * (w.x * (f[6] - f[4]) + u.x * (f[7] - f[5]));
  float gz = w.y * (w.x * (f[4] - f[0]) + u.x * (f[5] - f[1])) + u.y * (w.x * (f[6] - f[2]) + u.x * (f[7] - f[3]));
  return vec3(gx, gy, gz) / size;
}

#endif
#ifdef VKVR_SHADED
#include "raymarch_shading.glsl"
#endif
#include "trilinear_cell.glsl"

// --- fixed steps -----------------------------------------------------------

// -ln(1 - a) for an opacity a < 1, by its series where 1 - a would round.
float depthOfOpacity(float a) {
  if (a < 0.01) return a * (1.0 + a * (0.5 + a * (1.0 / 3.0 + a * 0.25)));
  return -log(1.0 - a);
}

// The optical depth a step of length dRay is given: the opacity model's
// opacity for the unit u, alpha_u = 1 - exp(-tau u) or min(tau u, 1),
// corrected for the step, 1 - (1 - alpha_u)^(dRay / u), or left as it is.
float stepDepth(float tau, float dRay) {
  float u = frame.march.y;
  if (kOpacityLinear) {
    float a = tau * u;
    if (a >= 1.0) return 1e30;
    float d = depthOfOpacity(a);
    return kCorrection ? d * dRay / u : d;
  }
  return tau * (kCorrection ? dRay : u);
}

// A step's (emitted, transmittance) for r times its length, the step taken
// as homogeneous: the transmittance to the power r, the emission in
// proportion to the opacity.
vec4 scaledStep(vec4 e, float r) {
  float t = pow(max(e.w, 0.0), r);
  e.rgb *= 1.0 - e.w > 1e-6 ? (1.0 - t) / (1.0 - e.w) : r;
  e.w = t;
  return e;
}

// A pre-integrated step's (emitted, transmittance): the table's entry for
// its front and back scalars.
vec4 preintegratedStep(float sFront, float sBack, float dRay) {
  float n1 = frame.preint.z - 1.0;
  vec2 g = clamp((vec2(sFront, sBack) - frame.preint.x) / (frame.preint.y - frame.preint.x), 0.0, 1.0) * n1;
  vec2 i0 = min(floor(g), vec2(n1 - 1.0));
  vec2 f = g - i0;
  int n = int(frame.preint.z), x = int(i0.x), y = int(i0.y);
  vec4 e = mix(mix(texelFetch(preintTexels, y * n + x), texelFetch(preintTexels, y * n + x + 1), f.x),
               mix(texelFetch(preintTexels, (y + 1) * n + x), texelFetch(preintTexels, (y + 1) * n + x + 1), f.x), f.y);
  // The table holds steps of length march.w; another length scales the
  // transmittance by the power and the emission in proportion to the opacity.
  float r = kCorrection ? dRay / frame.march.w : 1.0;
  if (r != 1.0) e = scaledStep(e, r);
  return e;
}

// A homogeneous step's (emitted, transmittance) from the table's (rgb, tau)
// at its back end (riemann) or averaged from both ends (trapezoid).
vec4 homogeneousStep(vec4 front, vec4 back, float dRay) {
  vec3 c = back.rgb;
  float tau = back.w;
  if (kIntegration == kTrapezoid) {
    tau = 0.5 * (front.w + back.w);
    // Williams-Max glow kappa tau averages: the colour is the tau-weighted mean.
    c = kGlow == kGlowWilliamsMax && front.w + back.w > 0.0 ? (front.rgb * front.w + back.rgb * back.w) / (front.w + back.w)
                                                            : 0.5 * (front.rgb + back.rgb);
  }
  return homogeneousPiece(dRay, stepDepth(tau, dRay) / dRay, c, kModel, kGlow);
}

// The light of a fixed step dRay long ending at p, as (emitted,
// transmittance): the table's entry there (front: the entry at the step's
// front, trapezoid) or the pre-integrated step from sFront (the scalar
// there); front and sFront move to p.
vec4 fixedStep(vec3 p, float dRay, inout TfCursor cursor, inout vec4 front, inout float sFront) {
  float s = fieldAt(p);
  vec4 light;
  if (kIntegration == kPreIntegrated) {
    light = preintegratedStep(sFront, s, dRay);
#ifdef VKVR_SHADED
    // The step's factors those of its sample: its light D E + S (1 - T)
    // (absorption_emission: both glows' tau S integrates to S (1 - T)).
    vec3 D, S;
    factorsAtPoint(p, D, S);
    light.rgb = D * light.rgb + S * (1.0 - light.w);
#endif
  } else {
    vec4 back = tfAt(cursor, s);
#ifdef VKVR_SHADED
    back = shadedEntry(p, back);
#endif
    light = homogeneousStep(front, back, dRay);
    front = back;
  }
  sFront = s;
  return light;
}

#ifdef VKVR_OBJECTS
#include "raymarch_objects.glsl"
#endif

// --- the ray ---------------------------------------------------------------

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (pixel.x >= int(frame.viewport.x) || pixel.y >= int(frame.viewport.y)) return;
  gTfCount = frame.dims.w;
  gTfMin = frame.decode.z;
  gTfStep = frame.decode.w;

  // The ray through the pixel's sample point (Camera::rayThrough), in S.
  vec2 px = vec2(pixel) + frame.viewport.zw;
  float wx = frame.window.x + px.x * (frame.window.y - frame.window.x) / frame.viewport.x;
  float wy = frame.window.w - px.y * (frame.window.w - frame.window.z) / frame.viewport.y;
  vec3 origin, dir;
  float depthPerT;
  if (kPerspective) {
    float d = frame.depthRange.z;
    float len = sqrt(wx * wx + wy * wy + d * d);
    origin = frame.eye.xyz;
    dir = (wx * frame.camU.xyz + wy * frame.camV.xyz - d * frame.camW.xyz) / len;
    depthPerT = d / len;
  } else {
    origin = frame.eye.xyz + wx * frame.camU.xyz + wy * frame.camV.xyz;
    dir = -frame.camW.xyz;
    depthPerT = 1.0;
  }
#if defined(VKVR_SHADED) || defined(VKVR_OBJECTS)
  gToEye = normalize(-(dir.x * frame.posX.xyz + dir.y * frame.posY.xyz + dir.z * frame.posZ.xyz));
#endif
#ifdef VKVR_SHADED
  gShade.cell = ivec3(-1);
#endif
  float t0 = frame.depthRange.x / depthPerT, t1 = frame.depthRange.y / depthPerT;
  for (int a = 0; a < 3; ++a) {  // the lattice's box (slabs)
    if (dir[a] != 0.0) {
      float ta = (frame.boxLo[a] - origin[a]) / dir[a], tb = (frame.boxHi[a] - origin[a]) / dir[a];
      t0 = max(t0, min(ta, tb));
      t1 = min(t1, max(ta, tb));
    } else if (origin[a] < frame.boxLo[a] || origin[a] > frame.boxHi[a]) {
      t1 = -1.0;
    }
  }
#ifdef VKVR_OBJECTS
  float tHit = imageLoad(hitImage, pixel).r;
  bool cut = tHit < t1;  // an opaque surface ends the ray inside the volume
  t1 = min(t1, tHit);
#endif

  vec4 texel = imageLoad(framebuffer, pixel);  // the background, transmittance 1
  vec3 C = vec3(0.0);
  float T = 1.0;
  float A = frame.march.z;
  uint taken = 0u, skipped = 0u;
  if (t1 > t0 && kCells) {
    CellWalk w = cellWalk(origin, dir, t0);
    float t = t0;
    while (t < t1) {
      float tn = walkExit(w);
#ifdef VKVR_OBJECTS
      // surface_step=last_sample: the cell piece the surface cuts is dropped
      // (exact: it is integrated to the hit, te = t1).
      if (kLastSample && cut && tn > t1 * (1.0 + kOnSurface)) break;
#endif
      float te = min(tn, t1);
      if (te > t) {
        CellSpan c = cellSpan(w.cell, origin, dir, t, te);
        // Empty space: the table gives nothing anywhere in the cell's range.
#ifdef VKVR_OBJECTS
        bool crossed = isoIn(c.vMin, c.vMax);
        if (crossed || !(c.vMax <= frame.empty.x || c.vMin >= frame.empty.y)) {
#else
        if (!(c.vMax <= frame.empty.x || c.vMin >= frame.empty.y)) {
#endif
#ifdef VKVR_SHADED
          if (w.cell != gShade.cell) loadShadeCell(w.cell);
          gSegU0 = c.a;
          gSegU1 = c.b;
          segmentCuts();
#endif
#ifdef VKVR_OBJECTS
          if (crossed) {
            if (integrateCellWithIsosurfaces(c.v, c.lo, c.size, c.a, c.b, te - t, C, T)) {
              ++taken;
              break;  // an opaque isosurface
            }
          } else {
            integrateCell(c.v, c.a, c.b, te - t, kModel, kGlow, C, T);
          }
#else
          integrateCell(c.v, c.a, c.b, te - t, kModel, kGlow, C, T);
#endif
        }
        ++taken;
        if (kEarlyTermination && 1.0 - T > A) break;
      }
      if (tn >= t1 || !walkOn(w, origin, dir, tn)) break;
      t = te;
    }
    atomicAdd(counters.cells, taken);
  } else if (t1 > t0) {
    // The first sample one step (or the pixel's jitter offset) past the entry,
    // or on the first view plane (depth (m + jitter) step) at or past it.
    float jitter = kJitter ? texelFetch(jitterTexels, (pixel.y % frame.coordStart.w) * frame.coordStart.w +
                                                           pixel.x % frame.coordStart.w).x
                           : (kViewPlanes ? 0.0 : 1.0);
    float step = frame.march.x;
    float dRay = kViewPlanes ? step / depthPerT : step;
    float tStart = kViewPlanes ? (ceil(t0 * depthPerT / step - jitter) + jitter) * dRay : t0 + jitter * dRay;
    // The step before the first ends at its sample or, where that lies
    // before the entry, at the entry (the field is not defined outside).
    float sFront = kIntegration == kRiemann ? 0.0 : fieldAt(origin + max(tStart - dRay, t0) * dir);
    TfCursor cursor = tfCursor();
    vec4 front = kIntegration == kTrapezoid ? tfAt(cursor, sFront) : vec4(0.0);
#ifdef VKVR_SHADED
    if (kIntegration == kTrapezoid) front = shadedEntry(origin + max(tStart - dRay, t0) * dir, front);
#endif
#ifdef VKVR_OBJECTS
    // Isosurfaces of the marched field: surface_step=exact cuts each step
    // at its crossings (crossStep), last_sample tracks the samples as VTK does.
    bool crossing = isoCount() > 0;
    IsoTrack track;
    bool tracked = false;
#endif
    for (int k = 0;; ++k) {
      float t = tStart + float(k) * dRay;
#ifdef VKVR_OBJECTS
      // surface_step=exact: a last, partial step from the previous sample to
      // the hit, part of a step long; last_sample: none (VTK's), but for a
      // sample on the surface. Past the ray's end without such a step, the
      // step to the end is still searched for crossings (exact).
      float tPrev = t - dRay;
      float part = 1.0;
      if (t > t1) {
        bool tail = !cut || (kLastSample && t > t1 * (1.0 + kOnSurface));
        if (tPrev >= t1 || (tail && (kLastSample || !crossing))) break;
        part = (t1 - tPrev) / dRay;
        t = t1;
        if (tail) {
          float tCut = tPrev;
          crossStep(origin, dir, max(tPrev, t0), t, dRay, tCut, cursor, front, sFront, C, T);
          break;
        }
      }
      if (crossing && !kLastSample) {
        float tCut = tPrev;
        if (crossStep(origin, dir, max(tPrev, t0), t, dRay, tCut, cursor, front, sFront, C, T)) {
          ++taken;
          break;  // an opaque isosurface
        }
        if (tCut > tPrev) part = (t - tCut) / dRay;  // the rest of the step
      }
#else
      if (t > t1) break;
#endif
      if (kSkipEmpty) {
        // The sample's cell (as fieldAt takes it) lies in a brick whose every
        // scalar the table maps to nothing: this sample and the ones surely
        // inside the brick (a thousandth of a step short of where the ray
        // leaves it) add no light; counted, not fetched.
        vec3 p = clamp(origin + t * dir, frame.boxLo.xyz, frame.boxHi.xyz);
        ivec3 brick = min(ivec3(floor(p)), frame.dims.xyz - 2) / frame.bricks.w;
        vec2 range = texelFetch(brickTexels, brick.x + frame.bricks.x * (brick.y + frame.bricks.y * brick.z)).xy;
        if (range.y <= frame.empty.x || range.x >= frame.empty.y) {
          vec3 lo = vec3(brick * frame.bricks.w), hi = min(lo + float(frame.bricks.w), frame.boxHi.xyz);
          float tExit = t1;
          for (int a = 0; a < 3; ++a)
            if (dir[a] != 0.0) tExit = min(tExit, ((dir[a] > 0.0 ? hi[a] : lo[a]) - origin[a]) / dir[a]);
          int more = max(int(floor((tExit - tStart) / dRay - 1e-3)) - k, 0);
          taken += 1u + uint(more);
          skipped += 1u + uint(more);
          k += more;
          continue;
        }
      }
      vec4 light = fixedStep(origin + t * dir, dRay, cursor, front, sFront);
#ifdef VKVR_OBJECTS
      if (part < 1.0) light = scaledStep(light, part);
#endif
      C += T * light.rgb;
      T *= light.w;
#ifdef VKVR_OBJECTS
      if (crossing && kLastSample) {
        if (!tracked) {
          track = isoTrack(sFront);
          tracked = true;
        } else if (isoTrackAt(track, origin + t * dir, sFront, C, T)) {
          ++taken;
          break;  // an opaque isosurface
        }
      }
#endif
      ++taken;
      if (kEarlyTermination && 1.0 - T > A) break;
    }
    atomicAdd(counters.samples, taken);
    if (kSkipEmpty) atomicAdd(counters.skipped, skipped);
  }
  // llvmpipe (lavapipe) ends every loop of an invocation, silently, once the
  // iterations of all its loops together reach 65535 (gallivm's
  // LP_MAX_TGSI_LOOP_ITERATIONS): a ray that needs more comes out short. This
  // loop of two iterations runs only one then; the renderer refuses the frame.
  int probed = 0;
  for (int i = 0; i < frame.loopProbe.x; ++i) ++probed;
  if (probed < frame.loopProbe.x) atomicAdd(counters.cutShort, 1u);
#ifdef VKVR_OBJECTS
  imageStore(framebuffer, pixel, vec4(C + T * texel.rgb, T * texel.a));  // a surface's texel: transmittance 0
#else
  imageStore(framebuffer, pixel, vec4(C + T * texel.rgb, T));
#endif
}
