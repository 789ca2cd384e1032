// The ray marcher's transfer function: the paper's table (below the first
// point the first entry, above the last the last, linear in between, two
// equal s a discontinuity that the entry after governs), exactly as the spec
// gives it (tf_table=exact) or baked into equally spaced entries
// (tf_table=N, kUniformTable: a point's s is computed, the search is one
// division). The includer declares
//   layout(constant_id = ...) const bool kUniformTable;
//   uniform samplerBuffer transferTexels;  texel i < n: (rgb, tau) of point i,
//                                          texel n + i: (s_i, 1 / (s_i+1 - s_i), 0, 0)
//                                          (0 where s_i+1 = s_i and for the last)
// and sets gTfCount, gTfMin and gTfStep (kUniformTable: s_i = gTfMin + i gTfStep)
// before any call.

int gTfCount;
float gTfMin, gTfStep;

float tfScalar(int i) {
  return kUniformTable ? gTfMin + float(i) * gTfStep : texelFetch(transferTexels, gTfCount + i).x;
}
vec4 tfValue(int i) { return texelFetch(transferTexels, i); }

// The number of points with s_i < s, or (orEqual) s_i <= s.
int tfCount(float s, bool orEqual) {
  if (kUniformTable) {
    // The division's rounding corrected against the points themselves.
    int i = clamp(int(floor((s - gTfMin) / gTfStep)) + 1, 0, gTfCount);
    if (i > 0 && (orEqual ? tfScalar(i - 1) > s : tfScalar(i - 1) >= s)) --i;
    if (i < gTfCount && (orEqual ? tfScalar(i) <= s : tfScalar(i) < s)) ++i;
    return i;
  }
  int lo = 0, hi = gTfCount;  // the answer lies in [lo, hi]
  while (lo < hi) {
    int mid = (lo + hi) / 2;
    float m = tfScalar(mid);
    if (orEqual ? m <= s : m < s) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}
int tfCountBelow(float s) { return tfCount(s, false); }
// The index of the last point with s_i <= s (-1 below the first).
int tfPieceAbove(float s) { return tfCount(s, true) - 1; }

// The table's linear piece k (between points k and k + 1; the constant first
// or last entry for k < 0 or k = n - 1) as value at s and slope in s:
// (rgb, tau)(s) = at + slope * (s - base).
struct TfLine {
  vec4 at, slope;
  float base;
};
TfLine tfLine(int k) {
  if (k < 0) return TfLine(tfValue(0), vec4(0.0), 0.0);
  if (k >= gTfCount - 1) return TfLine(tfValue(gTfCount - 1), vec4(0.0), 0.0);
  vec2 point = kUniformTable ? vec2(gTfMin + float(k) * gTfStep, 1.0 / gTfStep) : texelFetch(transferTexels, gTfCount + k).xy;
  vec4 v0 = tfValue(k);
  return TfLine(v0, (tfValue(k + 1) - v0) * point.y, point.x);
}

vec4 tfEvaluate(float s) {
  TfLine l = tfLine(tfPieceAbove(s));
  return l.at + l.slope * (s - l.base);
}

// The table's piece at the last lookup, kept along a ray: a fixed-step
// march's scalar changes little from sample to sample, so most lookups stay
// in the piece [lo, hi) of the last and need neither the search nor fetches.
struct TfCursor {
  TfLine line;
  float lo, hi;
};
TfCursor tfCursor() { return TfCursor(TfLine(vec4(0.0), vec4(0.0), 0.0), 1.0, 0.0); }  // empty: the first lookup searches

vec4 tfAt(inout TfCursor c, float s) {
  if (!(s >= c.lo && s < c.hi)) {
    int k = tfPieceAbove(s);
    c.line = tfLine(k);
    c.lo = k < 0 ? -3.4e38 : tfScalar(k);
    c.hi = k + 1 < gTfCount ? tfScalar(k + 1) : 3.4e38;
  }
  return c.line.at + c.line.slope * (s - c.line.base);
}
