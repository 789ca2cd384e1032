// One trilinear cell along a ray (trilinear_cell.h has the derivation).
#include "optics/trilinear_cell.h"

#include <algorithm>
#include <cmath>

namespace vkvr {
namespace {

using bernstein::Poly;

// s(x) and s'(x) by de Casteljau (the last two intermediate values give the
// derivative).
void evaluateWithSlope(const Poly<double, 4>& b, double x, double& value, double& slope) {
  const double y = 1 - x;
  const double p0 = y * b[0] + x * b[1], p1 = y * b[1] + x * b[2], p2 = y * b[2] + x * b[3];
  const double q0 = y * p0 + x * p1, q1 = y * p1 + x * p2;
  value = y * q0 + x * q1;
  slope = 3 * (q1 - q0);
}

// The roots of s' in (0, 1), ascending: s' = 3 (d0 (1-x)^2 + 2 d1 x (1-x) + d2 x^2)
// with d_k = b_{k+1} - b_k, i.e. A x^2 + B x + C with C = d0, B = 2 (d1 - d0),
// A = d0 - 2 d1 + d2; solved without cancellation (q = -(B + sign(B) sqrt(disc)) / 2,
// roots q / A and C / q).
int criticalPoints(const Poly<double, 4>& b, double out[2]) {
  const double d0 = b[1] - b[0], d1 = b[2] - b[1], d2 = b[3] - b[2];
  const double A = d0 - 2 * d1 + d2, B = 2 * (d1 - d0), C = d0;
  double r[2];
  int n = 0;
  if (A == 0) {
    if (B != 0) r[n++] = -C / B;
  } else {
    const double disc = B * B - 4 * A * C;
    if (disc >= 0) {
      const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
      r[n++] = q / A;
      if (q != 0) r[n++] = C / q;
    }
  }
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (r[i] > 0 && r[i] < 1) out[m++] = r[i];
  if (m == 2) {
    if (out[0] > out[1]) std::swap(out[0], out[1]);
    if (out[0] == out[1]) m = 1;
  }
  return m;
}

// The root of s(x) = c in (lo, hi), where s - c changes sign and s is
// monotone: Newton's method, falling back to bisection whenever a step
// leaves the bracket, until the bracket is a few ulps wide.
double bracketedRoot(const Poly<double, 4>& b, double c, double lo, double hi, double sLo) {
  const bool risingAtLo = sLo < c;  // s - c < 0 at lo
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double v, dv;
    evaluateWithSlope(b, x, v, dv);
    v -= c;
    if (v == 0) return x;
    if ((v < 0) == risingAtLo) lo = x;
    else hi = x;
    if (hi - lo <= 4e-16 * std::max(1.0, std::fabs(x))) break;
    const double next = dv != 0 ? x - v / dv : lo;
    x = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  return x;
}

// Calls visit(x0, x1, tau, colour) for every piece of the segment, front to back.
template <class Visit>
void forEachPiece(const Poly<double, 4>& s, const TransferFunction& tf, std::vector<double>& cuts, Visit&& visit) {
  cuts.clear();
  breakpointCuts(s, tf, cuts);
  double x0 = 0.0;
  for (size_t k = 0; k <= cuts.size(); ++k) {
    const double x1 = k < cuts.size() ? cuts[k] : 1.0;
    if (!(x1 > x0)) continue;
    const Poly<double, 4> sp = cuts.empty() ? s : bernstein::restrict(s, x0, x1);
    const TransferFunction::Affine table = tf.affineAt(bernstein::evaluate(sp, 0.5));
    Poly<double, 4> tau;
    Poly<glm::dvec3, 4> color;
    for (size_t i = 0; i < 4; ++i) {
      const TransferSample v = table(sp[i]);
      tau[i] = v.extinction;
      color[i] = v.color;
    }
    visit(x0, x1, tau, color);
    x0 = x1;
  }
}

}  // namespace

Poly<double, 4> scalarAlong(const TrilinearSegment& seg) {
  const std::array<double, 8>& f = seg.corner;
  const glm::dvec3 &u0 = seg.entry, &u1 = seg.exit;
  // f at the eight corners of the box spanned by u0 and u1, by interpolating
  // along x, then y, then z; v[a + 2b + 4c] has x from u_a, y from u_b, z from u_c.
  double ex[8];  // x interpolated: index (end in x) + 2 (corner j) + 4 (corner k)
  for (int jk = 0; jk < 4; ++jk) {
    const double lo = f[size_t(2 * jk)], hi = f[size_t(2 * jk + 1)];
    ex[2 * jk] = (1 - u0.x) * lo + u0.x * hi;
    ex[2 * jk + 1] = (1 - u1.x) * lo + u1.x * hi;
  }
  double ey[8];  // index a + 2 b + 4 k
  for (int k = 0; k < 2; ++k)
    for (int a = 0; a < 2; ++a) {
      const double lo = ex[a + 4 * k], hi = ex[a + 2 + 4 * k];
      ey[a + 4 * k] = (1 - u0.y) * lo + u0.y * hi;
      ey[a + 2 + 4 * k] = (1 - u1.y) * lo + u1.y * hi;
    }
  double v[8];  // index a + 2 b + 4 c
  for (int ab = 0; ab < 4; ++ab) {
    const double lo = ey[ab], hi = ey[ab + 4];
    v[ab] = (1 - u0.z) * lo + u0.z * hi;
    v[ab + 4] = (1 - u1.z) * lo + u1.z * hi;
  }
  return {v[0], (v[1] + v[2] + v[4]) / 3, (v[3] + v[5] + v[6]) / 3, v[7]};
}

void breakpointCuts(const Poly<double, 4>& s, const TransferFunction& tf, std::vector<double>& cuts) {
  const double lo = std::min(std::min(s[0], s[1]), std::min(s[2], s[3]));
  const double hi = std::max(std::max(s[0], s[1]), std::max(s[2], s[3]));
  // Only breakpoints strictly inside the coefficients' range can be taken in
  // (0, 1): a Bernstein polynomial reaches min or max b_k inside only if constant.
  const std::vector<double>& bp = tf.breakpoints();
  const auto first = std::upper_bound(bp.begin(), bp.end(), lo);
  const auto last = std::lower_bound(first, bp.end(), hi);
  if (first >= last) return;
  double ends[4] = {0.0, 0.0, 0.0, 1.0};
  double crit[2];
  const int nc = criticalPoints(s, crit);
  for (int i = 0; i < nc; ++i) ends[1 + i] = crit[i];
  ends[1 + nc] = 1.0;
  const size_t start = cuts.size();
  double sa = s[0];
  for (int m = 0; m <= nc; ++m) {  // monotone interval [ends[m], ends[m + 1]]
    const double xa = ends[m], xb = ends[m + 1];
    const double sb = m == nc ? s[3] : bernstein::evaluate(s, xb);
    for (auto it = first; it < last; ++it) {
      const double c = *it;
      if ((sa < c && c < sb) || (sb < c && c < sa)) cuts.push_back(bracketedRoot(s, c, xa, xb, sa));
      else if (c == sb && m < nc) cuts.push_back(xb);  // touches c at a critical point
    }
    sa = sb;
  }
  std::sort(cuts.begin() + std::ptrdiff_t(start), cuts.end());
  cuts.erase(std::unique(cuts.begin() + std::ptrdiff_t(start), cuts.end()), cuts.end());
}

void cellPieces(const TrilinearSegment& segment, const TransferFunction& tf, std::vector<double>& cuts,
                std::vector<CellPiece>& out) {
  forEachPiece(scalarAlong(segment), tf, cuts,
               [&](double x0, double x1, const Poly<double, 4>& tau, const Poly<glm::dvec3, 4>& color) {
                 CellPiece p;
                 p.x0 = x0;
                 p.x1 = x1;
                 p.piece.length = (x1 - x0) * segment.length;
                 p.piece.tau = tau;
                 p.piece.color = color;
                 out.push_back(p);
               });
}

PieceLight integrateTrilinearSegment(const TrilinearSegment& segment, const TransferFunction& tf,
                                     OpticalModel model, Glow glow, std::vector<double>& cuts) {
  PieceLight cell;
  forEachPiece(scalarAlong(segment), tf, cuts,
               [&](double x0, double x1, const Poly<double, 4>& tau, const Poly<glm::dvec3, 4>& color) {
                 // No extinction and no glow: nothing to integrate.
                 const bool clear = tau[0] == 0 && tau[1] == 0 && tau[2] == 0 && tau[3] == 0;
                 if (clear && (glow == Glow::WilliamsMax || model == OpticalModel::AbsorptionOnly ||
                               (color[0] == glm::dvec3(0.0) && color[1] == glm::dvec3(0.0) &&
                                color[2] == glm::dvec3(0.0) && color[3] == glm::dvec3(0.0))))
                   return;
                 CubicRayPiece p;
                 p.length = (x1 - x0) * segment.length;
                 p.tau = tau;
                 p.color = color;
                 const PieceLight light = integratePiece(p, model, glow);
                 cell.emitted += cell.transmittance * light.emitted;
                 cell.transmittance *= light.transmittance;
               });
  return cell;
}

}  // namespace vkvr
