// integratePiece and psi against an independent answer: adaptive
// Gauss-Kronrod (7/15) quadrature in long double of the defining integral
//   E = int_0^L g(u) exp(-int_0^u tau) du,  T = exp(-int_0^L tau),
// u the distance from the front (eye) end. For linear tau the inner integral
// is analytic (tau_f u + (tau_b - tau_f) u^2 / (2L)), so only the outer one is
// numeric. Tolerance: relative 1e-9 per channel (no absolute floor is needed:
// every non-zero reference is matched relatively; an exactly zero reference
// must be matched exactly).
#include "optics/optics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "optics/gauss_kronrod.h"

namespace vkvr {
namespace {

using namespace testing_reference;

TEST(OpticsReference, GaussKronrodIsExactForPolynomialsAndAccurateForExp) {
  for (int k = 0; k <= 22; ++k) {
    const Ld v = gk15([k](Ld x) { return std::pow(x, Ld(k)); }, 0, 1).value;
    EXPECT_NEAR(double(v * (k + 1) - 1), 0.0, 1e-17) << "x^" << k;
  }
  const Ld e = integrate([](Ld x) { return std::exp(-300 * x); }, 0, 1);
  EXPECT_NEAR(double(e * 300 / -std::expm1(Ld(-300)) - 1), 0.0, 1e-15);
}

struct Reference {
  Ld emitted[3];
  Ld transmittance;
};

// The defining integrals for one material, in long double.
Reference reference(const RayPiece& p, OpticalModel model, Glow glow) {
  const Ld L = p.length, tf = p.tauFront, tb = p.tauBack;
  auto tau = [&](Ld u) { return tf + (tb - tf) * u / L; };
  auto depth = [&](Ld u) { return tf * u + (tb - tf) * u * u / (2 * L); };
  Reference r{};
  r.transmittance = model == OpticalModel::EmissionOnly ? 1 : std::exp(-depth(L));
  for (int ch = 0; ch < 3; ++ch) {
    if (model == OpticalModel::AbsorptionOnly) continue;
    const Ld cf = p.colorFront[ch], cb = p.colorBack[ch];
    auto glowAt = [&](Ld u) {
      const Ld c = cf + (cb - cf) * u / L;
      return glow == Glow::WilliamsMax ? c * tau(u) : c;
    };
    auto attenuation = [&](Ld u) { return model == OpticalModel::EmissionOnly ? Ld(1) : std::exp(-depth(u)); };
    r.emitted[ch] = integrate([&](Ld u) { return glowAt(u) * attenuation(u); }, 0, L);
  }
  return r;
}

// Largest relative error seen, for the record (printed after the suite).
double gMaxRelative = 0;

// Relative error with an absolute floor at the smallest normal double: a
// reference that underflows in double (e^{-1000}) must come out (near) zero.
void expectRelative(double got, Ld want, double tol, const std::string& what) {
  const Ld floor = std::numeric_limits<double>::min();
  const double rel = double(std::fabs(Ld(got) - want) / std::max(std::fabs(want), floor));
  gMaxRelative = std::max(gMaxRelative, rel);
  EXPECT_LE(rel, tol) << what << ": got " << got << " want " << double(want);
}

std::string tag(double v) {
  std::ostringstream s;
  s << v;
  std::string t = s.str();
  for (char& c : t)
    if (c == '.') c = 'p';
    else if (c == '-') c = 'm';
    else if (c == '+') c = 'p';
  return t;
}

struct PieceCase {
  double tauFront, tauBack, length;
};

std::vector<PieceCase> pieceCases() {
  const double taus[] = {0, 1e-8, 1e-3, 0.5, 1, 5, 50, 200};
  const double lengths[] = {1e-3, 0.1, 1, 10};
  std::vector<PieceCase> cases;
  for (double f : taus)
    for (double b : taus)
      for (double l : lengths) cases.push_back({f, b, l});
  for (double t : {1e-3, 0.5, 1.0, 5.0, 50.0, 200.0})
    for (double l : lengths) {
      cases.push_back({t, t * (1 + 1e-7), l});
      cases.push_back({t * (1 + 1e-7), t, l});
      cases.push_back({t, t * (1 + 1e-3), l});  // near the series / closed-form switch
      cases.push_back({t * (1 + 0.2), t, l});
    }
  return cases;
}

class PieceVersusQuadrature : public testing::TestWithParam<PieceCase> {
 public:
  static void TearDownTestSuite() { std::printf("max relative error vs quadrature: %.3g\n", gMaxRelative); }
};

// Colours vary per channel so that front-only, back-only and mixed colours are
// all checked: (1 -> 0), (0 -> 1), (0.3 -> 0.7).
RayPiece pieceOf(const PieceCase& c) {
  RayPiece p;
  p.length = c.length;
  p.tauFront = c.tauFront;
  p.tauBack = c.tauBack;
  p.colorFront = {1.0, 0.0, 0.3};
  p.colorBack = {0.0, 1.0, 0.7};
  return p;
}

// One ctest entry per grid point (three checks each) keeps the suite's
// process count, and so its run time, small.
void checkEmissionAndTransmittance(const PieceCase& c) {
  const RayPiece p = pieceOf(c);
  for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder})
    for (OpticalModel model :
         {OpticalModel::AbsorptionEmission, OpticalModel::EmissionOnly, OpticalModel::AbsorptionOnly}) {
      const PieceLight got = integratePiece(p, model, glow);
      const Reference want = reference(p, model, glow);
      const std::string what = std::string(glow == Glow::WilliamsMax ? "williams_max" : "wilhelms_van_gelder") +
                               "/model" + std::to_string(int(model));
      for (int ch = 0; ch < 3; ++ch)
        expectRelative(got.emitted[ch], want.emitted[ch], 1e-9, what + " channel " + std::to_string(ch));
      expectRelative(got.transmittance, want.transmittance, 1e-12, what + " transmittance");
    }
}

// psi is the mean transmittance to the front end.
void checkPsi(const PieceCase& c) {
  const Ld a = Ld(c.tauFront) * c.length, b = Ld(c.tauBack) * c.length;
  const Ld want = integrate([&](Ld x) { return std::exp(-(a * x + (b - a) * x * x / 2)); }, 0, 1);
  expectRelative(psi(c.tauBack * c.length, c.tauFront * c.length), want, 1e-9, "psi");
}

// Overlapping materials: the summed glow sum_i kappa_i tau_i is quadratic.
void checkQuadraticGlowOfTwoMaterials(const PieceCase& c) {
  const double t2f = 0.25 * c.tauBack, t2b = 0.5 * c.tauFront;  // a second material
  const RayPiece p1 = pieceOf(c);
  RayPiece p2;
  p2.length = c.length;
  p2.tauFront = t2f;
  p2.tauBack = t2b;
  p2.colorFront = {0.2, 0.9, 0.0};
  p2.colorBack = {0.8, 0.1, 0.0};
  GlowPiece sum = glowPieceOf(p1, Glow::WilliamsMax);
  const GlowPiece g2 = glowPieceOf(p2, Glow::WilliamsMax);
  sum.tauFront += t2f;
  sum.tauBack += t2b;
  for (int k = 0; k < 3; ++k) sum.glowBernstein[k] += g2.glowBernstein[k];
  const PieceLight got = integrateGlowPiece(sum, OpticalModel::AbsorptionEmission);

  const Ld L = c.length;
  auto lin = [&](Ld f, Ld b, Ld u) { return f + (b - f) * u / L; };
  const Ld tf = Ld(c.tauFront) + t2f, tb = Ld(c.tauBack) + t2b;
  for (int ch = 0; ch < 3; ++ch) {
    const Ld want = integrate(
        [&](Ld u) {
          const Ld g = lin(p1.colorFront[ch], p1.colorBack[ch], u) * lin(p1.tauFront, p1.tauBack, u) +
                       lin(p2.colorFront[ch], p2.colorBack[ch], u) * lin(t2f, t2b, u);
          return g * std::exp(-(tf * u + (tb - tf) * u * u / (2 * L)));
        },
        0, L);
    expectRelative(got.emitted[ch], want, 1e-9, "channel " + std::to_string(ch));
  }
}

TEST_P(PieceVersusQuadrature, EmissionTransmittancePsiAndOverlapMatchToRelative1e9) {
  checkEmissionAndTransmittance(GetParam());
  checkPsi(GetParam());
  checkQuadraticGlowOfTwoMaterials(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Grid, PieceVersusQuadrature, testing::ValuesIn(pieceCases()),
                         [](const testing::TestParamInfo<PieceCase>& info) {
                           return "tf" + tag(info.param.tauFront) + "_tb" + tag(info.param.tauBack) + "_L" +
                                  tag(info.param.length) + "_" + std::to_string(info.index);
                         });

TEST(Optics, HomogeneousPieceHasTheTextbookForm) {
  // Moreland thesis node18: I = I0 e^{-tau D} + L (1 - e^{-tau D}) for constant kappa.
  RayPiece p;
  p.length = 2;
  p.tauFront = p.tauBack = 0.75;
  p.colorFront = p.colorBack = {0.5, 1.0, 2.0};
  const PieceLight l = integratePiece(p, OpticalModel::AbsorptionEmission, Glow::WilliamsMax);
  const double t = std::exp(-1.5);
  EXPECT_NEAR(l.transmittance, t, 1e-16);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(l.emitted[ch], p.colorFront[ch] * (1 - t), 1e-15);
}

TEST(Optics, ZeroLengthPieceIsTransparentAndDark) {
  RayPiece p;
  p.tauFront = p.tauBack = 3;
  p.colorFront = p.colorBack = glm::dvec3(1);
  const PieceLight l = integratePiece(p, OpticalModel::AbsorptionEmission, Glow::WilhelmsVanGelder);
  EXPECT_EQ(l.transmittance, 1.0);
  EXPECT_EQ(l.emitted, glm::dvec3(0));
}

TEST(Optics, VeryLargeOpticalDepthNeitherOverflowsNorLosesTheFrontColour) {
  RayPiece p;
  p.length = 1;
  p.tauFront = 1e6;
  p.tauBack = 3e6;
  p.colorFront = {0.25, 0.5, 1.0};
  p.colorBack = {1.0, 1.0, 1.0};
  const PieceLight l = integratePiece(p, OpticalModel::AbsorptionEmission, Glow::WilliamsMax);
  EXPECT_EQ(l.transmittance, 0.0);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(l.emitted[ch], p.colorFront[ch], 1e-5);
}

}  // namespace
}  // namespace vkvr
