// Exact segment integrals (docs/exact.md derives every formula used here).
//
// With x in [0, 1] from the front (eye) end to the back end and optical
// depths a = tauFront*L, b = tauBack*L, the optical depth from the front is
// O(x) = a x + c x^2 / 2 with c = b - a. Every emission integral is
// L * sum_k g_k B_k with B_k the quadratic Bernstein moments of e^{-O}, so
// the whole job is computing B0, B1, B2 to full relative precision. Three
// regimes, each chosen where the others lose digits:
//   small depth, max(a, b) <= 1: the closed forms cancel (erfcx(y0) and
//     T erfcx(y1) agree to many digits); e^{-O} is entire with |O| <= 1, and
//     an 8-point Gauss-Legendre rule integrates it with error
//     (8!)^4 / (17 (16!)^3) * |d^16/dx^16 (p e^{-O})| ~ 1.7e-23 * O(1e6) (p the
//     Bernstein polynomial; 1e6 is the Hermite growth of e^{-c x^2/2} for
//     |c| <= 1), i.e. below double rounding; 6 and 5 nodes suffice for
//     max(a, b) <= 1/8 and 1/64;
//   near-equal ends, |c| <= kNearEqual * max(a, b): the moment recurrences
//     below divide by c; instead expand e^{-c x^2/2} about the homogeneous
//     front: M_n = sum_j (-c/2)^j / j! E_{n+2j}(a), E_k(a) = int_0^1 x^k e^{-ax};
//   otherwise the Psi closed form of Moreland & Angel (erfcx when tau grows
//     away from the eye, Dawson when it falls), and the higher moments from
//     integrating d/dx e^{-O} = -(a + c x) e^{-O} by parts:
//       a M0 + c M1 = 1 - T,   a M1 + c M2 = M0 - T.
#include "optics/optics.h"

#include <cerf.h>

#include <array>
#include <cmath>

#include "optics/gauss_legendre.h"

namespace vkvr {
namespace {

constexpr double kSmallDepth = 1.0;
constexpr double kNearEqual = 0.125;
constexpr double kSqrtPi = 1.7724538509055160273;

// E_k(a) = int_0^1 x^k e^{-a x} dx for k = 0..K. Upward recurrence
// E_k = (k E_{k-1} - e^{-a}) / a is stable for a >= K; below that, the
// all-positive series E_K = e^{-a} sum_i a^i / ((K+1)...(K+1+i)) and the
// stable downward recurrence E_{k-1} = (a E_k + e^{-a}) / k.
template <size_t N>
void exponentialMoments(double a, std::array<double, N>& e) {
  constexpr int K = static_cast<int>(N) - 1;
  const double ea = std::exp(-a);
  if (a >= K) {
    e[0] = -std::expm1(-a) / a;
    for (int k = 1; k <= K; ++k) e[k] = (k * e[k - 1] - ea) / a;
    return;
  }
  double term = 1.0 / (K + 1), sum = term;
  for (int i = 1; i < 100000 && term > 1e-18 * sum; ++i) {
    term *= a / (K + 1 + i);
    sum += term;
  }
  e[K] = ea * sum;
  for (int k = K; k >= 1; --k) e[k - 1] = (a * e[k] + ea) / k;
}

TransmittanceMoments fromPowerMoments(double m0, double m1, double m2, double t) {
  TransmittanceMoments r;
  r.bernstein[0] = m0 - 2 * m1 + m2;
  r.bernstein[1] = 2 * (m1 - m2);
  r.bernstein[2] = m2;
  r.transmittance = t;
  return r;
}

template <int N>
TransmittanceMoments gaussMoments(double a, double b) {
  static const GaussLegendre<N> gl;
  TransmittanceMoments r;
  for (int i = 0; i < N; ++i) {
    const double x = gl.x[i], y = 1 - x;
    // O = a x (1 - x/2) + b x^2/2: two non-negative terms.
    const double f = gl.w[i] * std::exp(-(a * x * (1 - 0.5 * x) + 0.5 * b * x * x));
    r.bernstein[0] += y * y * f;
    r.bernstein[1] += 2 * x * y * f;
    r.bernstein[2] += x * x * f;
  }
  r.transmittance = std::exp(-0.5 * (a + b));
  return r;
}

// Thinner pieces need fewer nodes for the same (rounding-level) error: the
// rule's error falls with the depth's derivatives (measured against a
// 30-point rule over the whole regime: below 1e-14 relative at each tier).
TransmittanceMoments smallDepth(double a, double b) {
  const double m = std::max(a, b);
  if (m <= 1.0 / 64) return gaussMoments<5>(a, b);
  if (m <= 1.0 / 8) return gaussMoments<6>(a, b);
  return gaussMoments<8>(a, b);
}

TransmittanceMoments nearEqual(double a, double b) {
  constexpr int J = 24;
  std::array<double, 2 * J + 3> e;
  exponentialMoments(a, e);
  const double h = -0.5 * (b - a);
  double m[3] = {0, 0, 0}, coef = 1;  // coef = h^j / j!
  for (int j = 0; j <= J; ++j) {
    double largest = 0;
    for (int n = 0; n < 3; ++n) {
      const double term = coef * e[n + 2 * j];
      m[n] += term;
      largest = std::max(largest, std::fabs(term) / std::fabs(m[n]));
    }
    if (largest < 1e-17) break;
    coef *= h / (j + 1);
  }
  return fromPowerMoments(m[0], m[1], m[2], std::exp(-0.5 * (a + b)));
}

// Moreland & Angel's Psi = int_0^1 e^{-O}. With s = sqrt(|c|/2) and
// y_f = a / sqrt(2|c|), y_b = b / sqrt(2|c|) (both >= 0):
//   c > 0: Psi = (sqrt(pi)/2 / s) (erfcx(y_f) - T erfcx(y_b))
//   c < 0: Psi = (1 / s) (dawson(y_f) - T dawson(y_b))
// Both brackets are differences of positive terms whose ratio is at most
// max(T, 1 - kNearEqual) here, so nothing cancels badly and nothing overflows.
double psiClosedForm(double a, double b, double t) {
  const double c = b - a, r = std::sqrt(2 * std::fabs(c)), s = 0.5 * r;
  const double yf = a / r, yb = b / r;
  if (c > 0) return 0.5 * kSqrtPi * (erfcx(yf) - t * erfcx(yb)) / s;
  return (dawson(yf) - t * dawson(yb)) / s;
}

TransmittanceMoments closedForm(double a, double b) {
  const double c = b - a, t = std::exp(-0.5 * (a + b));
  const double m0 = psiClosedForm(a, b, t);
  const double m1 = (1 - t - a * m0) / c;
  const double m2 = (m0 - t - a * m1) / c;
  return fromPowerMoments(m0, m1, m2, t);
}

}  // namespace

TransmittanceMoments transmittanceMoments(double tauFrontD, double tauBackD) {
  const double a = tauFrontD, b = tauBackD, m = std::max(a, b);
  if (m <= kSmallDepth) return smallDepth(a, b);
  if (std::fabs(b - a) <= kNearEqual * m) return nearEqual(a, b);
  return closedForm(a, b);
}

double psi(double tauBackD, double tauFrontD) {
  const double a = tauFrontD, b = tauBackD, m = std::max(a, b);
  if (m > kSmallDepth && std::fabs(b - a) > kNearEqual * m) return psiClosedForm(a, b, std::exp(-0.5 * (a + b)));
  const TransmittanceMoments t = transmittanceMoments(a, b);
  return t.bernstein[0] + t.bernstein[1] + t.bernstein[2];
}

GlowPiece glowPieceOf(const RayPiece& piece, Glow glow) {
  GlowPiece g;
  g.length = piece.length;
  g.tauFront = piece.tauFront;
  g.tauBack = piece.tauBack;
  const glm::dvec3 &f = piece.colorFront, &k = piece.colorBack;
  if (glow == Glow::WilhelmsVanGelder) {
    g.glowBernstein[0] = f;
    g.glowBernstein[1] = 0.5 * (f + k);
    g.glowBernstein[2] = k;
  } else {  // g = kappa * tau, a product of two linears
    g.glowBernstein[0] = f * piece.tauFront;
    g.glowBernstein[1] = 0.5 * (f * piece.tauBack + k * piece.tauFront);
    g.glowBernstein[2] = k * piece.tauBack;
  }
  return g;
}

PieceLight integrateGlowPiece(const GlowPiece& piece, OpticalModel model) {
  PieceLight light;
  const double len = piece.length;
  if (!(len > 0)) return light;
  const double a = piece.tauFront * len, b = piece.tauBack * len;
  switch (model) {
    case OpticalModel::AbsorptionOnly:
      light.transmittance = std::exp(-0.5 * (a + b));
      return light;
    case OpticalModel::EmissionOnly:
      // Every quadratic Bernstein polynomial integrates to 1/3 over [0, 1].
      light.emitted = (len / 3) * (piece.glowBernstein[0] + piece.glowBernstein[1] + piece.glowBernstein[2]);
      return light;
    case OpticalModel::AbsorptionEmission: {
      const TransmittanceMoments t = transmittanceMoments(a, b);
      light.emitted = len * (piece.glowBernstein[0] * t.bernstein[0] + piece.glowBernstein[1] * t.bernstein[1] +
                             piece.glowBernstein[2] * t.bernstein[2]);
      light.transmittance = t.transmittance;
      return light;
    }
  }
  return light;
}

PieceLight integratePiece(const RayPiece& piece, OpticalModel model, Glow glow) {
  return integrateGlowPiece(glowPieceOf(piece, glow), model);
}

}  // namespace vkvr
