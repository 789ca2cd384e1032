// The ray marcher's isosurfaces of the marched field (raymarch.comp compiled
// with VKVR_OBJECTS; docs/raymarch.md, "Objects"). Under step=cells, and
// under fixed steps with surface_step=exact for the cell pieces each step
// spans: in each cell piece the roots of the trilinear interpolant's cubic s(x) = v, found
// as integrateCell finds the table's points (criticalPoints splits the piece
// into monotone intervals, bracketedRoot finds the one root in each), front
// to back. The volume is integrated between crossings; at each the surface's
// colour c', lit (shading.glsl) with the interpolant's normal -grad s/|grad s|
// where shaded, composites as I := alpha c' + (1 - alpha) I, and an opaque one
// ends the ray: the exact integrator's answer (renderer/exact).
// The isosurface table (vk/object_pass.cpp): texel 0 x the count; per
// isosurface i, texel 1 + 2i (value, opacity, shaded, 0), 2 + 2i (colour, 0).
// Fixed steps with surface_step=last_sample do what vtkOpenGLGPUVolumeRayCastMapper's
// isosurface blend mode does (isoTrack below).
// Needs trilinear_cell.glsl, shading.glsl and raymarch.comp's cellGradient,
// worldGradient, worldFromEye, gToEye, the cell walk and fixedStep first.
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

// The crossings of the isosurfaces by the cell's piece from u0 to u1 (cell
// coordinates), as piece parameters xs in [0, 1], ascending (ties: the
// earlier object in front), and which isosurface each is; their count.
int isoCrossings(float f[8], vec3 u0, vec3 u1, out float xs[kMaxCrossings], out int which[kMaxCrossings]) {
  vec4 b = scalarAlong(f, u0, u1);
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
      int k = n++;  // insertion, ascending x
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
  return n;
}

// Isosurface i composited behind (C, T) at cell coordinates u of the cell at
// lo with size and corners f: its colour, lit with -grad s/|grad s| there
// where shaded, at its opacity; true where it is opaque.
bool compositeIsosurface(int i, float f[8], vec3 lo, vec3 size, vec3 u, inout vec3 C, inout float T) {
  vec4 entry = texelFetch(isoTexels, 1 + 2 * i);
  vec3 c = texelFetch(isoTexels, 2 + 2 * i).rgb;
  if (entry.z != 0.0) {  // shaded, where the gradient gives a normal
    vec3 g = worldGradient(cellGradient(f, size, u));
    float len = length(g);
    if (len > 0.0) {
      vec3 D, S;
      lightFactors(-g / len, worldFromEye(lo + u * size), gToEye, D, S);
      c = c * D + S;
    }
  }
  C += T * entry.y * c;
  T *= 1.0 - entry.y;
  return entry.y >= 1.0;
}

// The cell's piece from u0 to u1 (cell coordinates; world length L; the cell
// at lo with size in S) with its isosurface crossings, composited behind
// (C, T); true where an opaque one ended the ray.
bool integrateCellWithIsosurfaces(float f[8], vec3 lo, vec3 size, vec3 u0, vec3 u1, float L, inout vec3 C,
                                  inout float T) {
  float xs[kMaxCrossings];
  int which[kMaxCrossings];
  int n = isoCrossings(f, u0, u1, xs, which);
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
    if (compositeIsosurface(which[j], f, lo, size, uc, C, T)) return true;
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

// Fixed steps, surface_step=exact: the crossings of the trilinear interpolant
// in the step (ta, tb] (ta: the previous sample, or the entry), found in the
// cell pieces the step spans as step=cells finds them. At each, front to
// back, the step is cut: its light from the last cut tCut to the crossing, a
// partial step as to a mesh's hit (fixedStep's light there, scaledStep for
// the fraction), then the surface composited. True where an opaque one ended
// the ray; tCut is then where the rest of the step starts.
bool crossStep(vec3 origin, vec3 dir, float ta, float tb, float dRay, inout float tCut, inout TfCursor cursor,
               inout vec4 front, inout float sFront, inout vec3 C, inout float T) {
  CellWalk w = cellWalk(origin, dir, ta);
  float t = ta;
  for (;;) {
    float tn = walkExit(w);
    float te = min(tn, tb);
    if (te > t) {
      CellSpan c = cellSpan(w.cell, origin, dir, t, te);
      if (isoIn(c.vMin, c.vMax)) {
        float xs[kMaxCrossings];
        int which[kMaxCrossings];
        int n = isoCrossings(c.v, c.a, c.b, xs, which);
        for (int j = 0; j < n; ++j) {
          float tc = mix(t, te, xs[j]);
          vec4 light = scaledStep(fixedStep(origin + tc * dir, dRay, cursor, front, sFront), (tc - tCut) / dRay);
          C += T * light.rgb;
          T *= light.w;
          tCut = tc;
          if (compositeIsosurface(which[j], c.v, c.lo, c.size, mix(c.a, c.b, xs[j]), C, T)) return true;
        }
      }
    }
    if (tn >= tb || !walkOn(w, origin, dir, tn)) break;
    t = te;
  }
  return false;
}

// Fixed steps, surface_step=last_sample: vtkOpenGLGPUVolumeRayCastMapper's
// isosurface blend mode (vtkVolumeShaderComposer's ShadingSingleInput). The
// isovalues sorted, between -inf and +inf; the ray keeps the interval index
// of its first sample's scalar (the last value at or below it) and, at each
// later sample, where its scalar has left the interval, composites the
// isovalue it passed on that side, at the sample (not at the crossing), and
// moves the index by one: one surface per sample at most, so one of two
// isovalues passed in one step is drawn a sample late (or, where the scalar
// comes back, not at all), and a step that leaves and re-enters the interval
// between two samples shows nothing.
struct IsoTrack {
  float v[kMaxIsosurfaces + 2];
  int which[kMaxIsosurfaces + 2];
  int index;
};
IsoTrack isoTrack(float s) {
  IsoTrack k;
  int n = isoCount();
  k.v[0] = -3e38;
  for (int i = 0; i < kMaxIsosurfaces; ++i) {
    if (i >= n) break;
    float v = texelFetch(isoTexels, 1 + 2 * i).x;
    int j = i + 1;  // insertion, ascending (ties: the earlier object first)
    while (j > 1 && k.v[j - 1] > v) {
      k.v[j] = k.v[j - 1];
      k.which[j] = k.which[j - 1];
      --j;
    }
    k.v[j] = v;
    k.which[j] = i;
  }
  k.v[n + 1] = 3e38;
  k.index = 0;
  for (int i = 1; i <= kMaxIsosurfaces; ++i)
    if (i <= n && k.v[i] <= s) k.index = i;
  return k;
}
// The sample at p with scalar s: the isosurface it shows, composited there
// (lit with the interpolant's normal at p); true where an opaque one ended the ray.
bool isoTrackAt(inout IsoTrack k, vec3 p, float s, inout vec3 C, inout float T) {
  int i = -1;
  if (s < k.v[k.index]) {
    i = k.which[k.index];
    --k.index;
  } else if (s > k.v[k.index + 1]) {
    ++k.index;
    i = k.which[k.index];
  }
  if (i < 0) return false;
  CellSpan c = cellSpan(min(ivec3(floor(indexOf(p))), frame.dims.xyz - 2), p, vec3(0.0), 0.0, 0.0);
  return compositeIsosurface(i, c.v, c.lo, c.size, c.a, C, T);
}
