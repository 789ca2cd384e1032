// One trilinear cell along a ray (trilinear_cell.h has the derivation).
#include "optics/trilinear_cell.h"

#include <algorithm>
#include <cmath>

namespace vkvr {
namespace {

using bernstein::Poly;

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

glm::dvec3 cellGradient(const std::array<double, 8>& f, const glm::dvec3& u) {
  glm::dvec3 g(0.0);
  // Differences of the corners along each axis, weighted bilinearly in the other two.
  for (int c = 0; c < 8; ++c) {
    const int i = c & 1, j = (c >> 1) & 1, k = c >> 2;
    const double wx = i ? u.x : 1 - u.x, wy = j ? u.y : 1 - u.y, wz = k ? u.z : 1 - u.z;
    const double v = f[size_t(c)];
    g.x += (i ? v : -v) * wy * wz;
    g.y += (j ? v : -v) * wx * wz;
    g.z += (k ? v : -v) * wx * wy;
  }
  return g;
}

Poly<glm::dvec3, 3> gradientAlong(const TrilinearSegment& seg) {
  const glm::dvec3 &u0 = seg.entry, &u1 = seg.exit;
  // Component a does not depend on u_a, so each mixed point takes the other
  // two coordinates one from each end.
  glm::dvec3 mid;
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    glm::dvec3 p = u0, q = u0;
    p[b] = u1[b];
    q[c] = u1[c];
    mid[a] = 0.5 * (cellGradient(seg.corner, p)[a] + cellGradient(seg.corner, q)[a]);
  }
  return {cellGradient(seg.corner, u0), mid, cellGradient(seg.corner, u1)};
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
  const bernstein::MonotonePieces<4> pieces = bernstein::monotonePieces(s);  // once for every breakpoint
  const size_t start = cuts.size();
  for (auto it = first; it < last; ++it) bernstein::levelRoots(s, pieces, *it, cuts);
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
