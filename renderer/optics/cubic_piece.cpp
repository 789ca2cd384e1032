// The cubic piece integral (cubic_piece.h; docs/exact.md derives the tiers).
#include "optics/cubic_piece.h"

#include <algorithm>
#include <cmath>

#include "optics/gauss_legendre.h"

namespace vkvr {
namespace {

using bernstein::Poly;

// The n-point rule on [0, 1] as the matrices that take Bernstein
// coefficients to values at the nodes: O(x_i) = sum_k depth[i][k] O_k for the
// quartic optical depth, and the weighted degree-six basis
// moment[i][k] = w_i B_k(x_i), so that sum_i moment[i][k] e^{-O(x_i)} is the
// rule's value of the Bernstein moment int_0^1 B_k(x) e^{-O(x)} dx.
template <int N>
struct MomentRule {
  std::array<std::array<double, 5>, N> depth{};
  std::array<std::array<double, 7>, N> moment{};
  MomentRule() {
    const GaussLegendre<N> gl;
    for (size_t i = 0; i < size_t(N); ++i) {
      const double x = gl.x[i], y = 1 - x;
      for (size_t k = 0; k < 5; ++k) depth[i][k] = bernstein::binomial(4, k) * std::pow(x, k) * std::pow(y, 4 - k);
      for (size_t k = 0; k < 7; ++k)
        moment[i][k] = gl.w[i] * bernstein::binomial(6, k) * std::pow(x, k) * std::pow(y, 6 - k);
    }
  }
};

// The Bernstein moments int_0^1 B_k(x) e^{-O(x)} dx, k = 0..6, of a part
// whose optical depth (Bernstein, O_0 = 0) rises to O(1) = d <= kPartDepth,
// by the n-point rule: no cancellation (every term is non-negative).
template <int N>
Poly<double, 7> momentsBy(const Poly<double, 5>& o) {
  static const MomentRule<N> rule;
  Poly<double, 7> m{};
  for (size_t i = 0; i < size_t(N); ++i) {
    double depth = 0;
    for (size_t k = 0; k < 5; ++k) depth += rule.depth[i][k] * o[k];
    const double e = std::exp(-depth);
    for (size_t k = 0; k < 7; ++k) m[k] += rule.moment[i][k] * e;
  }
  return m;
}

// The fewest nodes whose measured worst relative error at depth d is about
// 1e-12 or below (docs/exact.md, "The cubic piece integral").
Poly<double, 7> moments(const Poly<double, 5>& o, double d) {
  if (d <= 1e-4) return momentsBy<7>(o);
  if (d <= 1e-3) return momentsBy<8>(o);
  if (d <= 1.0 / 64) return momentsBy<9>(o);
  if (d <= 1.0 / 8) return momentsBy<11>(o);
  if (d <= 0.25) return momentsBy<12>(o);
  if (d <= 0.5) return momentsBy<13>(o);
  return momentsBy<15>(o);
}

glm::dvec3 weighted(const Poly<glm::dvec3, 7>& g, const Poly<double, 7>& m) {
  glm::dvec3 sum(0.0);
  for (size_t k = 0; k < 7; ++k) sum += m[k] * g[k];
  return sum;
}

// O(x) = L int_0^x tau, Bernstein (O_0 = 0, O_4 = the piece's depth).
Poly<double, 5> depthOf(double length, const Poly<double, 4>& tau) {
  Poly<double, 4> lengthTau;
  for (size_t k = 0; k < 4; ++k) lengthTau[k] = length * tau[k];
  return bernstein::integral(lengthTau);
}

// sum_k g_k m_k for the glow of one material, without forming it: under
// williams_max g_{i+j} gathers w_ij kappa_i tau_j (bernstein::multiply), so
// the sum is sum_i kappa_i sum_j w_ij tau_j m_{i+j}; under
// wilhelms_van_gelder g is the colour raised to degree six, g_k =
// sum_i E_ki c_i, so the sum is sum_i c_i sum_k E_ki m_k. The same terms as
// weighted(glowPieceOf(...)), regrouped: a third of the multiplications.
glm::dvec3 weightedOneMaterial(const CubicRayPiece& p, Glow glow, const Poly<double, 7>& m) {
  glm::dvec3 sum(0.0);
  if (glow == Glow::WilliamsMax) {
    for (size_t i = 0; i < 4; ++i) {
      double s = 0;
      for (size_t j = 0; j < 4; ++j) s += bernstein::kProductWeights<4, 4>[i][j] * p.tau[j] * m[i + j];
      sum += s * p.color[i];
    }
    return sum;
  }
  static const auto elevation = [] {  // E_ki: the cubic basis in the sextic one
    std::array<std::array<double, 4>, 7> e{};
    for (size_t i = 0; i < 4; ++i) {
      Poly<double, 4> unit{};
      unit[i] = 1;
      const Poly<double, 7> up = bernstein::elevate<7>(unit);
      for (size_t k = 0; k < 7; ++k) e[k][i] = up[k];
    }
    return e;
  }();
  for (size_t i = 0; i < 4; ++i) {
    double s = 0;
    for (size_t k = 0; k < 7; ++k) s += elevation[k][i] * m[k];
    sum += s * p.color[i];
  }
  return sum;
}

}  // namespace

CubicGlowPiece glowPieceOf(const CubicRayPiece& piece, Glow glow) {
  CubicGlowPiece g;
  g.length = piece.length;
  g.tau = piece.tau;
  if (glow == Glow::WilhelmsVanGelder) {
    g.glow = bernstein::elevate<7>(piece.color);
  } else {
    g.glow = bernstein::multiply(piece.color, piece.tau);
  }
  return g;
}

PieceLight integrateGlowPiece(const CubicGlowPiece& piece, OpticalModel model) {
  PieceLight light;
  const double len = piece.length;
  if (!(len > 0)) return light;
  const Poly<double, 5> depth = depthOf(len, piece.tau);
  const double total = depth[4];
  switch (model) {
    case OpticalModel::AbsorptionOnly:
      light.transmittance = std::exp(-total);
      return light;
    case OpticalModel::EmissionOnly: {
      // Every degree-six Bernstein polynomial integrates to 1/7 over [0, 1].
      glm::dvec3 sum(0.0);
      for (const glm::dvec3& g : piece.glow) sum += g;
      light.emitted = (len / 7) * sum;
      return light;
    }
    case OpticalModel::AbsorptionEmission:
      break;
  }
  light.transmittance = std::exp(-total);
  if (total <= kPartDepth) {
    light.emitted = len * weighted(piece.glow, moments(depth, total));
    return light;
  }
  // Parts of depth <= kPartDepth, front to back, by halving: the depth at a
  // part's ends is the exact antiderivative, so every split is decided on
  // exact numbers (up to rounding) and the parts tile [0, 1]. Each part is
  // integrated as a piece of its own: glow and depth restricted to it (the
  // depth less its value at the part's front), times e^{-O(a)} (b - a).
  glm::dvec3 glowBound(0.0);  // max_k g_k per channel: g(x) <= glowBound on [0, 1]
  for (const glm::dvec3& g : piece.glow) glowBound = glm::max(glowBound, g);
  glm::dvec3 emitted(0.0);
  double a = 0.0, depthA = 0.0;
  while (a < 1.0) {
    // What the rest of the piece can still emit, e^{-O(a)} L (1 - a) max g:
    // once that is negligible beside what has been emitted, stop.
    const glm::dvec3 rest = std::exp(-depthA) * len * (1 - a) * glowBound;
    if (rest.r <= 1e-14 * len * emitted.r && rest.g <= 1e-14 * len * emitted.g && rest.b <= 1e-14 * len * emitted.b)
      break;
    double b = 1.0, depthB = total;
    while (depthB - depthA > kPartDepth && 0.5 * (a + b) > a) {
      b = 0.5 * (a + b);
      depthB = bernstein::evaluate(depth, b);
    }
    Poly<double, 5> part = bernstein::restrict(depth, a, b);
    for (double& o : part) o -= depthA;
    emitted += (std::exp(-depthA) * (b - a)) *
               weighted(bernstein::restrict(piece.glow, a, b), moments(part, depthB - depthA));
    a = b;
    depthA = depthB;
  }
  light.emitted = len * emitted;
  return light;
}

PieceLight integratePiece(const CubicRayPiece& piece, OpticalModel model, Glow glow) {
  // The common case, absorption plus emission on one part, by the moments
  // directly; everything else through the glow's Bernstein form.
  if (model == OpticalModel::AbsorptionEmission && piece.length > 0) {
    const Poly<double, 5> depth = depthOf(piece.length, piece.tau);
    if (depth[4] <= kPartDepth) {
      PieceLight light;
      light.transmittance = std::exp(-depth[4]);
      light.emitted = piece.length * weightedOneMaterial(piece, glow, moments(depth, depth[4]));
      return light;
    }
  }
  return integrateGlowPiece(glowPieceOf(piece, glow), model);
}

}  // namespace vkvr
