// The cubic piece integral (cubic_piece.h; docs/exact.md derives the tiers).
#include "optics/cubic_piece.h"

#include <algorithm>
#include <cmath>

#include "optics/gauss_legendre.h"

namespace vkvr {
namespace {

using bernstein::Poly;

// What one part needs: the monomial coefficients of the optical depth O(x)
// and of the glow g(x) over the whole piece, and the piece length.
struct Integrand {
  Poly<double, 5> depth;     // O(x), monomial
  Poly<glm::dvec3, 7> glow;  // g(x), monomial
};

template <int N>
glm::dvec3 gaussPart(const Integrand& f, double a, double b) {
  static const GaussLegendre<N> gl;
  const double h = b - a;
  glm::dvec3 sum(0.0);
  for (int i = 0; i < N; ++i) {
    const double x = a + h * gl.x[size_t(i)];
    sum += (gl.w[size_t(i)] * std::exp(-bernstein::horner(f.depth, x))) * bernstein::horner(f.glow, x);
  }
  return h * sum;
}

// int_a^b g e^{-O} on a part of optical depth d = O(b) - O(a) <= kPartDepth:
// the fewest nodes whose measured worst relative error at that depth is
// about 1e-12 or below (docs/exact.md, "Cubic pieces").
glm::dvec3 integratePart(const Integrand& f, double a, double b, double d) {
  if (d <= 1e-4) return gaussPart<7>(f, a, b);
  if (d <= 1e-3) return gaussPart<8>(f, a, b);
  if (d <= 1.0 / 64) return gaussPart<9>(f, a, b);
  if (d <= 1.0 / 8) return gaussPart<11>(f, a, b);
  if (d <= 0.25) return gaussPart<12>(f, a, b);
  if (d <= 0.5) return gaussPart<13>(f, a, b);
  return gaussPart<15>(f, a, b);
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

namespace detail {

bernstein::Poly<double, 5> opticalDepth(double length, const Poly<double, 4>& tau) {
  Poly<double, 4> lengthTau;
  for (size_t k = 0; k < 4; ++k) lengthTau[k] = length * tau[k];
  return bernstein::integral(lengthTau);
}

const double* gaussNodes(int n) {
  static const GaussLegendre<8> g8;
  static const GaussLegendre<16> g16;
  return n == 8 ? g8.x.data() : g16.x.data();
}

const double* gaussWeights(int n) {
  static const GaussLegendre<8> g8;
  static const GaussLegendre<16> g16;
  return n == 8 ? g8.w.data() : g16.w.data();
}

}  // namespace detail

PieceLight integrateGlowPiece(const CubicGlowPiece& piece, OpticalModel model) {
  PieceLight light;
  const double len = piece.length;
  if (!(len > 0)) return light;
  const Poly<double, 5> depth = detail::opticalDepth(len, piece.tau);  // O(x), Bernstein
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
  Integrand f;
  f.depth = bernstein::toMonomial(depth);
  f.glow = bernstein::toMonomial(piece.glow);
  glm::dvec3 glowBound(0.0);  // max_k g_k per channel: g(x) <= glowBound on [0, 1]
  for (const glm::dvec3& g : piece.glow) glowBound = glm::max(glowBound, g);
  static const std::vector<double> kNoCuts;
  light.emitted = len * detail::sumParts(depth, len, glowBound, kNoCuts,
                                         [&](double a, double b, double d) { return integratePart(f, a, b, d); });
  return light;
}

PieceLight integratePiece(const CubicRayPiece& piece, OpticalModel model, Glow glow) {
  return integrateGlowPiece(glowPieceOf(piece, glow), model);
}

}  // namespace vkvr
