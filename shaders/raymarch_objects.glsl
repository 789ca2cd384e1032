// The ray marcher's isosurfaces of the marched field (raymarch.comp compiled
// with VKVR_OBJECTS; docs/raymarch.md, "Objects"), under step=cells: in each
// cell piece the roots of the trilinear interpolant's cubic s(x) = v, found
// as integrateCell finds the table's points (criticalPoints splits the piece
// into monotone intervals, bracketedRoot finds the one root in each), front
// to back. The volume is integrated between crossings; at each the surface's
// colour c', lit (shading.glsl) with the interpolant's normal -grad s/|grad s|
// where shaded, composites as I := alpha c' + (1 - alpha) I, and an opaque one
// ends the ray: the exact integrator's answer (renderer/exact).
// The isosurface table (vk/object_pass.cpp): texel 0 x the count; per
// isosurface i, texel 1 + 2i (value, opacity, shaded, 0), 2 + 2i (colour, 0).
// Needs trilinear_cell.glsl, shading.glsl and raymarch.comp's cellGradient,
// worldGradient, worldFromEye and gToEye first.
layout(set = 1, binding = 1) uniform samplerBuffer isoTexels;

// Loops over the isosurfaces run to this constant bound (and break), so that
// the compiler unrolls them: lavapipe counts every loop iteration of an
// invocation against its budget (raymarch.comp's main, at its end).
const int kMaxIsosurfaces = 4;  // raymarch_renderer.cpp's
const int kMaxCrossings = 3 * kMaxIsosurfaces;  // 3 monotone intervals

int isoCount() { return int(texelFetch(isoTexels, 0).x); }

// Whether an isosurface's value lies in [lo, hi] (a cell that may hold it).
bool isoIn(float lo, float hi) {
  int count = isoCount();
  for (int i = 0; i < kMaxIsosurfaces; ++i) {
    if (i >= count) break;
    float v = texelFetch(isoTexels, 1 + 2 * i).x;
    if (lo <= v && v <= hi) return true;
  }
  return false;
}

// The cell's piece from u0 to u1 (cell coordinates; world length L; the cell
// at lo with size in S) with its isosurface crossings, composited behind
// (C, T); true where an opaque one ended the ray.
bool integrateCellWithIsosurfaces(float f[8], vec3 lo, vec3 size, vec3 u0, vec3 u1, float L, inout vec3 C,
                                  inout float T) {
  vec4 b = scalarAlong(f, u0, u1);
  float xs[kMaxCrossings];
  int which[kMaxCrossings];
  int n = 0;
  vec2 crit;
  int nc = criticalPoints(b, crit);
  float ends[4] = float[](0.0, crit.x, nc > 1 ? crit.y : 1.0, 1.0);
  if (nc == 0) ends[1] = 1.0;
  float sa = b.x;
  for (int m = 0; m <= nc; ++m) {  // the monotone interval [ends[m], ends[m + 1]]
    float xa = ends[m], xb = ends[m + 1];
    float sb = m == nc ? b.w : cubicAt(b, xb);
    for (int i = 0; i < kMaxIsosurfaces; ++i) {
      if (i >= isoCount()) break;
      float v = texelFetch(isoTexels, 1 + 2 * i).x;
      // A crossing at the piece's front belongs to the piece before it.
      if (!((sa < v && v <= sb) || (sb <= v && v < sa)) || (m == 0 && sa == v)) continue;
      float x = sb == v ? xb : bracketedRoot(b, v, xa, xb, sa);
      int k = n++;  // insertion, ascending x (ties: the earlier object in front)
      while (k > 0 && xs[k - 1] > x) {
        xs[k] = xs[k - 1];
        which[k] = which[k - 1];
        --k;
      }
      xs[k] = x;
      which[k] = i;
    }
    sa = sb;
  }
  float x0 = 0.0;
  for (int j = 0; j < n; ++j) {
    float x = xs[j];
    vec3 ua = mix(u0, u1, x0), uc = mix(u0, u1, x);
    if (x > x0) {
#ifdef VKVR_SHADED
      gSegU0 = ua;
      gSegU1 = uc;
      segmentCuts();
#endif
      integrateCell(f, ua, uc, (x - x0) * L, kModel, kGlow, C, T);
    }
    x0 = x;
    vec4 entry = texelFetch(isoTexels, 1 + 2 * which[j]);
    vec3 c = texelFetch(isoTexels, 2 + 2 * which[j]).rgb;
    if (entry.z != 0.0) {  // shaded, where the gradient gives a normal
      vec3 g = worldGradient(cellGradient(f, size, uc));
      float len = length(g);
      if (len > 0.0) {
        vec3 D, S;
        lightFactors(-g / len, worldFromEye(lo + uc * size), gToEye, D, S);
        c = c * D + S;
      }
    }
    C += T * entry.y * c;
    T *= 1.0 - entry.y;
    if (entry.y >= 1.0) return true;
  }
  if (x0 < 1.0) {
    vec3 ua = mix(u0, u1, x0);
#ifdef VKVR_SHADED
    gSegU0 = ua;
    gSegU1 = u1;
    segmentCuts();
#endif
    integrateCell(f, ua, u1, (1.0 - x0) * L, kModel, kGlow, C, T);
  }
  return false;
}
