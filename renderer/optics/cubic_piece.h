// The optical model's integral along a piece of ray on which extinction is a
// cubic in distance and the glow a polynomial of degree at most six: a piece
// of a trilinear cell between transfer-function breakpoints
// (trilinear_cell.h), where the scalar is a cubic and extinction and colour
// are linear in it; under williams_max the glow kappa * tau is their product
// (degree six), under wilhelms_van_gelder the colour itself; where grids
// overlap, extinctions add and so do glows.
//
// With x in [0, 1] from the front (eye) end to the back and L the length,
//     O(x) = L int_0^x tau              (a quartic: the exact antiderivative)
//     transmittance = e^{-O(1)},  emitted = L int_0^1 g(x) e^{-O(x)} dx.
// The emission has no closed form. It is summed by Gauss-Legendre rules on
// parts of the piece of optical depth at most kPartDepth each (so e^{-O}
// falls by at most that factor's exponential within a part), with the number
// of nodes chosen by the part's depth from measured tiers (docs/exact.md):
// every tier's worst relative error, over random and adversarial cubics
// against adaptive quadrature in long double, is below 1e-11; the bound the
// tests assert is 1e-9. Parts whose remaining glow, at most
// e^{-O(start)} L (1 - start) max g_k, is below 1e-14 of what the piece has
// emitted so far are not summed.
//
// The linear pieces of optics.h (tets, cell data) are the special case of
// constant-slope tau; they keep their closed forms there.
#pragma once

#include <cmath>
#include <vector>

#include "optics/bernstein.h"
#include "optics/optics.h"

namespace vkvr {

struct CubicRayPiece {
  double length = 0.0;
  bernstein::Poly<double, 4> tau{};        // extinction, Bernstein coefficients in x (front to back)
  bernstein::Poly<glm::dvec3, 4> color{};  // kappa (williams_max) or the glow (wilhelms_van_gelder)
};

struct CubicGlowPiece {
  double length = 0.0;
  bernstein::Poly<double, 4> tau{};
  bernstein::Poly<glm::dvec3, 7> glow{};  // g(x), degree six
};

// The glow of one material on a cubic piece (williams_max: kappa * tau;
// wilhelms_van_gelder: the colour, raised to degree six).
CubicGlowPiece glowPieceOf(const CubicRayPiece& piece, Glow glow);

// emitted and transmittance of the piece; model selects what attenuates
// (emission_only: nothing; absorption_only: no glow).
PieceLight integrateGlowPiece(const CubicGlowPiece& piece, OpticalModel model);

PieceLight integratePiece(const CubicRayPiece& piece, OpticalModel model, Glow glow);

// The optical depth of a part above which a part is split in two.
inline constexpr double kPartDepth = 1.0;

// Beyond polynomial glows: the emission L int_0^1 g(x) e^{-O(x)} dx of a
// piece whose glow g is any function, smooth between the given cuts (in
// (0, 1), ascending) and at most glowBound per channel, with the extinction
// tau a cubic as above: a shaded glow, whose lighting factor varies along
// the piece (optics/shading.h). The same parts of depth <= kPartDepth, also
// ended at every cut, each summed by an adaptive Gauss-Legendre rule (16
// nodes against 8, halving where they disagree) to about 1e-11 of the
// part's emission, not by the fixed tiers, which hold for polynomials only.
template <class GlowAt>
PieceLight integrateGlowFunction(double length, const bernstein::Poly<double, 4>& tau, const glm::dvec3& glowBound,
                                 const std::vector<double>& cuts, OpticalModel model, GlowAt&& glowAt);

namespace detail {

// The depth O(x) of a piece (the exact antiderivative of L tau, Bernstein).
bernstein::Poly<double, 5> opticalDepth(double length, const bernstein::Poly<double, 4>& tau);

// Sums part(a, b, O(a), O(b)) over the parts of [0, 1], front to back: each
// of optical depth at most kPartDepth (by halving; the depth at every end is
// the exact antiderivative, so the parts tile [0, 1]) and ended at every
// cut. Once what the rest of the piece can still emit, e^{-O(a)} L (1 - a)
// glowBound, is below 1e-14 of what it has emitted, the remaining parts are
// not summed.
template <class Part>
glm::dvec3 sumParts(const bernstein::Poly<double, 5>& depth, double length, const glm::dvec3& glowBound,
                    const std::vector<double>& cuts, Part&& part) {
  glm::dvec3 emitted(0.0);
  double a = 0.0, depthA = 0.0;
  size_t cut = 0;
  while (a < 1.0) {
    const glm::dvec3 rest = std::exp(-depthA) * length * (1 - a) * glowBound;
    if (rest.r <= 1e-14 * length * emitted.r && rest.g <= 1e-14 * length * emitted.g &&
        rest.b <= 1e-14 * length * emitted.b)
      break;
    while (cut < cuts.size() && cuts[cut] <= a) ++cut;
    double b = cut < cuts.size() ? cuts[cut] : 1.0;
    double depthB = b == 1.0 ? depth[4] : bernstein::evaluate(depth, b);
    while (depthB - depthA > kPartDepth && 0.5 * (a + b) > a) {
      b = 0.5 * (a + b);
      depthB = bernstein::evaluate(depth, b);
    }
    emitted += part(a, b, depthA, depthB);
    a = b;
    depthA = depthB;
  }
  return emitted;
}

template <class F>
glm::dvec3 gaussRule(const F& f, double a, double b, const double* x, const double* w, int n) {
  glm::dvec3 sum(0.0);
  for (int i = 0; i < n; ++i) sum += w[i] * f(a + (b - a) * x[i]);
  return (b - a) * sum;
}

const double* gaussNodes(int n);    // Gauss-Legendre on [0, 1], n = 8 or 16
const double* gaussWeights(int n);

// int_a^b f, given fine = the 16-node rule on [a, b]: accepted where the
// 8-node rule agrees with it to the interval's share (by length) of the
// tolerance, else the two halves by the same test.
template <class F>
glm::dvec3 adaptiveGauss(const F& f, double a, double b, double tolerancePerLength, int depth,
                         const glm::dvec3& fine) {
  const glm::dvec3 coarse = gaussRule(f, a, b, gaussNodes(8), gaussWeights(8), 8);
  const glm::dvec3 err = glm::abs(fine - coarse);
  if (depth >= 40 || std::max(err.r, std::max(err.g, err.b)) <= tolerancePerLength * (b - a)) return fine;
  const double m = 0.5 * (a + b);
  const glm::dvec3 left = gaussRule(f, a, m, gaussNodes(16), gaussWeights(16), 16);
  const glm::dvec3 right = gaussRule(f, m, b, gaussNodes(16), gaussWeights(16), 16);
  return adaptiveGauss(f, a, m, tolerancePerLength, depth + 1, left) +
         adaptiveGauss(f, m, b, tolerancePerLength, depth + 1, right);
}

}  // namespace detail

template <class GlowAt>
PieceLight integrateGlowFunction(double length, const bernstein::Poly<double, 4>& tau, const glm::dvec3& glowBound,
                                 const std::vector<double>& cuts, OpticalModel model, GlowAt&& glowAt) {
  PieceLight light;
  if (!(length > 0)) return light;
  bernstein::Poly<double, 5> depth{};
  if (model != OpticalModel::EmissionOnly) depth = detail::opticalDepth(length, tau);
  light.transmittance = std::exp(-depth[4]);
  if (model == OpticalModel::AbsorptionOnly) return light;
  auto integrand = [&](double x) { return std::exp(-bernstein::evaluate(depth, x)) * glowAt(x); };
  light.emitted = length * detail::sumParts(depth, length, glowBound, cuts, [&](double a, double b, double, double) {
    const glm::dvec3 fine = detail::gaussRule(integrand, a, b, detail::gaussNodes(16), detail::gaussWeights(16), 16);
    const double scale = std::max(fine.r, std::max(fine.g, fine.b));
    return detail::adaptiveGauss(integrand, a, b, 1e-11 * scale / (b - a), 0, fine);
  });
  return light;
}

}  // namespace vkvr
