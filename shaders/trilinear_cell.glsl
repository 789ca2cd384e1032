// One cell of a trilinear lattice integrated exactly along a ray, in float:
// the GLSL twin of the exact integrator's per-cell integral (renderer/exact).
// Inside the cell the scalar along the ray is the cubic s(x) = trilinear(A +
// x B), x in [0, 1] from the entry (front) to the exit. The segment is cut
// where s crosses a transfer-function point (on each interval where s is
// monotone, at most one root per point: safeguarded Newton), so that on each
// piece the colour and the extinction are the table's linear functions of s.
// The optical depth of a piece is the exact antiderivative of tau(s(x)) (a
// quartic); the emission is the 5-point Gauss rule on parts of optical depth
// at most 1, where the rule is exact to float precision (optics.glsl).
// Needs optics.glsl and raymarch_tf.glsl included first.

// s(x) = c.x + c.y x + c.z x^2 + c.w x^3.
float cubicAt(vec4 c, float x) { return c.x + x * (c.y + x * (c.z + x * c.w)); }
float cubicSlope(vec4 c, float x) { return c.y + x * (2.0 * c.z + x * 3.0 * c.w); }

// The cubic of the trilinear interpolant of the corners v (index i + 2j + 4k
// for the corner at (i, j, k)) along A + x B in cell coordinates.
vec4 cellCubic(float v[8], vec3 A, vec3 B) {
  float k1 = v[1] - v[0], k2 = v[2] - v[0], k3 = v[4] - v[0];
  float k4 = v[3] - v[1] - v[2] + v[0];          // uv
  float k5 = v[5] - v[1] - v[4] + v[0];          // uw
  float k6 = v[6] - v[2] - v[4] + v[0];          // vw
  float k7 = v[7] - v[3] - v[5] - v[6] + v[1] + v[2] + v[4] - v[0];  // uvw
  float a0 = A.x, b0 = A.y, e0 = A.z, a1 = B.x, b1 = B.y, e1 = B.z;
  float c0 = v[0] + k1 * a0 + k2 * b0 + k3 * e0 + k4 * a0 * b0 + k5 * a0 * e0 + k6 * b0 * e0 + k7 * a0 * b0 * e0;
  float c1 = k1 * a1 + k2 * b1 + k3 * e1 + k4 * (a0 * b1 + a1 * b0) + k5 * (a0 * e1 + a1 * e0) + k6 * (b0 * e1 + b1 * e0) +
             k7 * (a1 * b0 * e0 + a0 * b1 * e0 + a0 * b0 * e1);
  float c2 = k4 * a1 * b1 + k5 * a1 * e1 + k6 * b1 * e1 + k7 * (a1 * b1 * e0 + a1 * b0 * e1 + a0 * b1 * e1);
  float c3 = k7 * a1 * b1 * e1;
  return vec4(c0, c1, c2, c3);
}

// The x in (lo, hi) where s(x) = b, s monotone on [lo, hi] and b strictly
// between s(lo) and s(hi): Newton's steps kept inside the shrinking bracket,
// bisection where a step would leave it.
float cubicRoot(vec4 c, float b, float lo, float hi) {
  bool riseLo = cubicAt(c, lo) < b;  // the sign of s - b at lo
  float x = 0.5 * (lo + hi);
  for (int i = 0; i < 40; ++i) {
    float f = cubicAt(c, x) - b;
    if (f == 0.0) return x;
    if ((f < 0.0) == riseLo) lo = x;
    else hi = x;
    float d = cubicSlope(c, x);
    float next = d != 0.0 ? x - f / d : lo;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (abs(next - x) <= 1e-7 * max(1.0, abs(x)) || hi - lo <= 1e-7) return next;
    x = next;
  }
  return x;
}

// P's polynomial x (P.x + x (P.y + x (P.z + x P.w))).
float quartic(vec4 P, float x) { return x * (P.x + x * (P.y + x * (P.z + x * P.w))); }

// The piece [xa, xb] of the segment (length L in world units), on which s
// crosses no transfer-function point, composited behind (C, T).
void cellPiece(vec4 c, float xa, float xb, float L, int model, int glow, inout vec3 C, inout float T) {
  if (!(xb > xa)) return;
  TfLine line = tfLine(tfPieceAbove(cubicAt(c, 0.5 * (xa + xb))));
  // tau(x) = tau0 + mt (c.y x + c.z x^2 + c.w x^3); P(x) = int_0^x tau.
  float mt = line.slope.w;
  float tau0 = line.at.w + mt * (c.x - line.base);
  vec4 P = vec4(tau0, 0.5 * mt * c.y, mt * c.z / 3.0, 0.25 * mt * c.w);
  if (model == kAbsorptionOnly) {
    T *= exp(-L * max(quartic(P, xb) - quartic(P, xa), 0.0));
    return;
  }
  float depth = model == kEmissionOnly ? 0.0 : L * max(quartic(P, xb) - quartic(P, xa), 0.0);
  int parts = clamp(int(ceil(depth / kSmallDepth)), 1, 64);
  float h = (xb - xa) / float(parts);
  for (int p = 0; p < parts; ++p) {
    float p0 = xa + float(p) * h;
    float d0 = quartic(P, p0);
    vec3 e = vec3(0.0);
    for (int i = kGauss5; i < kGauss5 + 5; ++i) {
      float x = p0 + h * kGaussX[i];
      vec4 value = line.at + line.slope * (cubicAt(c, x) - line.base);
      vec3 g = glow == kGlowWilliamsMax ? value.rgb * max(value.w, 0.0) : value.rgb;
      e += kGaussW[i] * g * (model == kEmissionOnly ? 1.0 : exp(-L * (quartic(P, x) - d0)));
    }
    C += T * (L * h) * e;
    if (model != kEmissionOnly) T *= exp(-L * max(quartic(P, p0 + h) - d0, 0.0));
  }
}

// The cell's segment from A (front) to A + B (cell coordinates in [0, 1]^3),
// of world length L, composited behind (C, T): cut at the roots of
// s(x) = s_k on each interval where s is monotone, front to back.
void integrateCell(float v[8], vec3 A, vec3 B, float L, int model, int glow, inout vec3 C, inout float T) {
  vec4 c = cellCubic(v, A, B);
  // Where s' = c.y + 2 c.z x + 3 c.w x^2 vanishes inside (0, 1).
  float ends[4];
  int n = 0;
  ends[n++] = 0.0;
  float qa = 3.0 * c.w, qb = 2.0 * c.z, qc = c.y;
  float r0 = 2.0, r1 = 2.0;
  if (abs(qa) > 1e-12 * (abs(qb) + abs(qc))) {
    float disc = qb * qb - 4.0 * qa * qc;
    if (disc > 0.0) {
      float q = -0.5 * (qb + sign(qb == 0.0 ? 1.0 : qb) * sqrt(disc));
      r0 = q / qa;
      r1 = q != 0.0 ? qc / q : 2.0;
    }
  } else if (qb != 0.0) {
    r0 = -qc / qb;
  }
  if (r0 > r1) {
    float t = r0;
    r0 = r1;
    r1 = t;
  }
  if (r0 > 0.0 && r0 < 1.0) ends[n++] = r0;
  if (r1 > 0.0 && r1 < 1.0 && r1 > ends[n - 1]) ends[n++] = r1;
  ends[n++] = 1.0;

  float xPrev = 0.0;
  for (int m = 0; m + 1 < n; ++m) {
    float xa = ends[m], xb = ends[m + 1];
    float sa = cubicAt(c, xa), sb = cubicAt(c, xb);
    // The table's points strictly between sa and sb, in the order the ray meets them.
    int first = tfPieceAbove(min(sa, sb)) + 1, last = tfCountBelow(max(sa, sb)) - 1;
    bool rising = sb > sa;
    for (int j = 0; j <= last - first; ++j) {
      int k = rising ? first + j : last - j;
      int neighbour = rising ? k - 1 : k + 1;
      float b = tfScalar(k);
      if (j > 0 && tfScalar(neighbour) == b) continue;  // a discontinuity is one point
      float x = cubicRoot(c, b, xPrev, xb);
      cellPiece(c, xPrev, x, L, model, glow, C, T);
      xPrev = x;
    }
    cellPiece(c, xPrev, xb, L, model, glow, C, T);
    xPrev = xb;
  }
}
