// One cell of a trilinear lattice integrated exactly along a ray, in float:
// the GLSL twin of renderer/optics/trilinear_cell.cpp (integrateTrilinearSegment;
// its header derives the math), function for function:
//   scalarAlong      s(x) = f(u0 + x (u1 - u0)), x in [0, 1] from the entry
//                    (front), as Bernstein coefficients: the blossom of f, i.e.
//                    f at the corners of the box spanned by u0 and u1;
//   criticalPoints   the roots of s' in (0, 1);
//   bracketedRoot    on an interval where s is monotone, the root of s = s_k
//                    (Newton's method kept inside its bracket);
//   integrateCell    the segment cut at every breakpoint root (and at the
//                    critical points: a cut the C++ makes only where s touches a
//                    breakpoint there, which changes no integral);
//   cellPiece        each piece: s restricted to it (restrictCubic), under the
//                    table's affine piece at its midpoint; its light as
//                    renderer/optics/cubic_piece.cpp: the optical depth the
//                    exact antiderivative of tau(s) (a quartic), the emission
//                    the 5-point Gauss rule on parts of optical depth at most 1
//                    (exact to float precision there, optics.glsl), composited
//                    front to back.
// tests/vk/optics_glsl_test.cpp proves it agrees with the C++ on random cells.
// Needs optics.glsl and raymarch_tf.glsl included first; with VKVR_SHADED
// also raymarch_shading.glsl, whose shadedGlow lights each Gauss node and
// whose gCuts end pieces where the lighting kinks (cellPieceCut).

// s(x) and s'(x) by de Casteljau (the last two intermediate values give the slope).
void evaluateWithSlope(vec4 b, float x, out float value, out float slope) {
  float y = 1.0 - x;
  float p0 = y * b.x + x * b.y, p1 = y * b.y + x * b.z, p2 = y * b.z + x * b.w;
  float q0 = y * p0 + x * p1, q1 = y * p1 + x * p2;
  value = y * q0 + x * q1;
  slope = 3.0 * (q1 - q0);
}
float cubicAt(vec4 b, float x) {
  float value, slope;
  evaluateWithSlope(b, x, value, slope);
  return value;
}
// A quartic's Bernstein coefficients (p0..p3, p4) at x.
float quarticAt(vec4 p, float p4, float x) {
  float y = 1.0 - x;
  vec4 q = vec4(y * p.x + x * p.y, y * p.y + x * p.z, y * p.z + x * p.w, y * p.w + x * p4);
  vec3 r = vec3(y * q.x + x * q.y, y * q.y + x * q.z, y * q.z + x * q.w);
  return y * (y * r.x + x * r.y) + x * (y * r.y + x * r.z);
}

// The cubic restricted to [x0, x1] (as bernstein::restrict): de Casteljau's
// left part at x1, then the right part of that at x0 / x1.
vec4 restrictCubic(vec4 b, float x0, float x1) {
  float t = x1;
  vec3 p = mix(b.xyz, b.yzw, t);
  vec2 q = mix(p.xy, p.yz, t);
  vec4 left = vec4(b.x, p.x, q.x, mix(q.x, q.y, t));
  t = x1 > 0.0 ? x0 / x1 : 0.0;
  p = mix(left.xyz, left.yzw, t);
  q = mix(p.xy, p.yz, t);
  return vec4(mix(q.x, q.y, t), q.y, p.z, left.w);
}

// f (corners f[i + 2j + 4k]) along the segment from u0 to u1 in cell
// coordinates: f at the box corners, interpolated along x, then y, then z;
// v[a + 2b + 4c] takes x from u_a, y from u_b, z from u_c.
vec4 scalarAlong(float f[8], vec3 u0, vec3 u1) {
  float ex[8];
  for (int jk = 0; jk < 4; ++jk) {
    float lo = f[2 * jk], hi = f[2 * jk + 1];
    ex[2 * jk] = (1.0 - u0.x) * lo + u0.x * hi;
    ex[2 * jk + 1] = (1.0 - u1.x) * lo + u1.x * hi;
  }
  float ey[8];
  for (int k = 0; k < 2; ++k)
    for (int a = 0; a < 2; ++a) {
      float lo = ex[a + 4 * k], hi = ex[a + 2 + 4 * k];
      ey[a + 4 * k] = (1.0 - u0.y) * lo + u0.y * hi;
      ey[a + 2 + 4 * k] = (1.0 - u1.y) * lo + u1.y * hi;
    }
  float v[8];
  for (int ab = 0; ab < 4; ++ab) {
    float lo = ey[ab], hi = ey[ab + 4];
    v[ab] = (1.0 - u0.z) * lo + u0.z * hi;
    v[ab + 4] = (1.0 - u1.z) * lo + u1.z * hi;
  }
  return vec4(v[0], (v[1] + v[2] + v[4]) / 3.0, (v[3] + v[5] + v[6]) / 3.0, v[7]);
}

// The roots of s' in (0, 1), ascending, in r.x, r.y; returns how many. s' =
// 3 (d0 (1-x)^2 + 2 d1 x (1-x) + d2 x^2), i.e. A x^2 + B x + C, solved without
// cancellation.
int criticalPoints(vec4 b, out vec2 r) {
  float d0 = b.y - b.x, d1 = b.z - b.y, d2 = b.w - b.z;
  float A = d0 - 2.0 * d1 + d2, B = 2.0 * (d1 - d0), C = d0;
  float roots[2];
  int n = 0;
  if (A == 0.0) {
    if (B != 0.0) roots[n++] = -C / B;
  } else {
    float disc = B * B - 4.0 * A * C;
    if (disc >= 0.0) {
      float q = -0.5 * (B + (B < 0.0 ? -1.0 : 1.0) * sqrt(disc));
      roots[n++] = q / A;
      if (q != 0.0) roots[n++] = C / q;
    }
  }
  int m = 0;
  r = vec2(0.0);
  for (int i = 0; i < n; ++i)
    if (roots[i] > 0.0 && roots[i] < 1.0) r[m++] = roots[i];
  if (m == 2) {
    if (r.x > r.y) r = r.yx;
    if (r.x == r.y) m = 1;
  }
  return m;
}

// The root of s(x) = c in (lo, hi), where s - c changes sign and s is
// monotone: Newton's method, bisection whenever a step leaves the bracket,
// until the bracket is a few ulps of float wide.
float bracketedRoot(vec4 b, float c, float lo, float hi, float sLo) {
  bool risingAtLo = sLo < c;
  float x = 0.5 * (lo + hi);
  for (int it = 0; it < 60; ++it) {
    float v, dv;
    evaluateWithSlope(b, x, v, dv);
    v -= c;
    if (v == 0.0) return x;
    if ((v < 0.0) == risingAtLo) lo = x;
    else hi = x;
    if (hi - lo <= 4e-7 * max(1.0, abs(x))) break;
    float next = dv != 0.0 ? x - v / dv : lo;
    x = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  return x;
}

// The piece [x0, x1] of the segment (length L in world units), on which s
// crosses no table point, composited behind (C, T). As the C++ does, s is
// restricted to the piece, whose Bernstein coefficients then lie about the
// piece's scalars: the table is affine there, so tau(s(y)) has the
// coefficients tau(sp_k) (y in [0, 1] over the piece) and O(y) / (L (x1 - x0))
// those of its antiderivative.
void cellPiece(vec4 b, float x0, float x1, float L, int model, int glow, inout vec3 C, inout float T) {
  if (!(x1 > x0)) return;
  vec4 sp = x0 == 0.0 && x1 == 1.0 ? b : restrictCubic(b, x0, x1);
  float len = L * (x1 - x0);
  TfLine line = tfLine(tfPieceAbove(cubicAt(sp, 0.5)));
  vec4 tau = line.at.w + line.slope.w * (sp - line.base);
  vec4 P = vec4(0.0, tau.x, tau.x + tau.y, tau.x + tau.y + tau.z) * 0.25;
  float P4 = 0.25 * (tau.x + tau.y + tau.z + tau.w);  // O(1) / len
  if (model == kAbsorptionOnly) {
    T *= exp(-len * max(P4, 0.0));
    return;
  }
  float depth = model == kEmissionOnly ? 0.0 : len * max(P4, 0.0);
  int parts = clamp(int(ceil(depth / kSmallDepth)), 1, 64);
#ifdef VKVR_SHADED
  parts = max(parts, int(ceil(float(kShadedParts) * (x1 - x0))));  // kShadedParts per cell segment
#endif
  float h = 1.0 / float(parts);
  for (int p = 0; p < parts; ++p) {
    float a = float(p) * h;
    float d0 = quarticAt(P, P4, a);
    vec3 e = vec3(0.0);
    for (int i = kGauss5; i < kGauss5 + 5; ++i) {
      float y = a + h * kGaussX[i];
      vec4 value = line.at + line.slope * (cubicAt(sp, y) - line.base);
      vec3 g = glow == kGlowWilliamsMax ? value.rgb * max(value.w, 0.0) : value.rgb;
#ifdef VKVR_SHADED
      g = shadedGlow(g, value.w, x0 + (x1 - x0) * y);
#endif
      e += kGaussW[i] * g * (model == kEmissionOnly ? 1.0 : exp(-len * (quarticAt(P, P4, y) - d0)));
    }
    C += T * (len * h) * e;
    if (model != kEmissionOnly) T *= exp(-len * max(quarticAt(P, P4, a + h) - d0, 0.0));
  }
}

// cellPiece on [x0, x1], cut where the lighting kinks (VKVR_SHADED).
void cellPieceCut(vec4 b, float x0, float x1, float L, int model, int glow, inout vec3 C, inout float T) {
#ifdef VKVR_SHADED
  for (int i = 0; i < gCutCount; ++i)
    if (gCuts[i] > x0 && gCuts[i] < x1) {
      cellPiece(b, x0, gCuts[i], L, model, glow, C, T);
      x0 = gCuts[i];
    }
#endif
  cellPiece(b, x0, x1, L, model, glow, C, T);
}

// The cell's segment from u0 (front) to u1 (cell coordinates in [0, 1]^3), of
// world length L, composited behind (C, T).
void integrateCell(float f[8], vec3 u0, vec3 u1, float L, int model, int glow, inout vec3 C, inout float T) {
  vec4 b = scalarAlong(f, u0, u1);
  // Only table points strictly inside the coefficients' range can be met in
  // (0, 1) (a Bernstein polynomial reaches min or max b_k inside only if constant).
  float lo = min(min(b.x, b.y), min(b.z, b.w)), hi = max(max(b.x, b.y), max(b.z, b.w));
  int first = tfPieceAbove(lo) + 1, last = tfCountBelow(hi) - 1;
  if (first > last) {
    cellPieceCut(b, 0.0, 1.0, L, model, glow, C, T);
    return;
  }
  vec2 crit;
  int nc = criticalPoints(b, crit);
  float ends[4] = float[](0.0, crit.x, nc > 1 ? crit.y : 1.0, 1.0);
  if (nc == 0) ends[1] = 1.0;
  float x0 = 0.0, sa = b.x;
  for (int m = 0; m <= nc; ++m) {  // the monotone interval [ends[m], ends[m + 1]], front to back
    float xa = ends[m], xb = ends[m + 1];
    float sb = m == nc ? b.w : cubicAt(b, xb);
    bool rising = sb > sa;
    for (int j = 0; j <= last - first; ++j) {  // the points in the order the ray meets them
      int k = rising ? first + j : last - j;
      float c = tfScalar(k);
      if (j > 0 && tfScalar(rising ? k - 1 : k + 1) == c) continue;  // a discontinuity is one point
      if (!((sa < c && c < sb) || (sb < c && c < sa))) continue;
      float x = bracketedRoot(b, c, max(xa, x0), xb, sa);
      cellPieceCut(b, x0, x, L, model, glow, C, T);
      x0 = x;
    }
    cellPieceCut(b, x0, xb, L, model, glow, C, T);
    x0 = xb;
    sa = sb;
  }
}
