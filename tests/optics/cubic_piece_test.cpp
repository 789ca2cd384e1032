// The cubic piece integral against the defining integrals, computed here in
// long double by adaptive Gauss-Kronrod quadrature (gauss_kronrod.h):
//   E = int_0^L g(u) exp(-O(u)) du,  O(u) = int_0^u tau,  T = exp(-O(L)),
// with tau and the colour evaluated in the power basis (expanded here from
// their Bernstein coefficients) and O(u) its term-by-term antiderivative. Pieces: random non-negative cubics (some with zero
// coefficients, some with a double root inside, some concentrated at one
// end) scaled to optical depths from 1e-8 to 300, both glows, all three
// models; linear pieces against the closed forms of optics.h. Tolerance:
// 1e-9 relative per channel (the bound).
#include "optics/cubic_piece.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "optics/gauss_kronrod.h"
#include "optics/shading.h"

namespace vkvr {
namespace {

using namespace testing_reference;

// The power-basis coefficients of a Bernstein polynomial, expanded here term
// by term: C(n,k) x^k (1-x)^(n-k) = sum_j C(n,k) C(n-k,j) (-1)^j x^(k+j).
template <size_t N>
std::array<Ld, N> powerCoefficients(const std::array<Ld, N>& b) {
  auto binom = [](size_t n, size_t k) {
    Ld r = 1;
    for (size_t i = 1; i <= k; ++i) r = r * Ld(n - k + i) / Ld(i);
    return r;
  };
  std::array<Ld, N> m{};
  for (size_t k = 0; k < N; ++k)
    for (size_t j = 0; k + j < N; ++j) m[k + j] += b[k] * binom(N - 1, k) * binom(N - 1 - k, j) * (j % 2 ? -1 : 1);
  return m;
}

template <size_t N>
Ld power(const std::array<Ld, N>& m, Ld x) {
  Ld r = 0;
  for (size_t j = N; j-- > 0;) r = r * x + m[j];
  return r;
}

struct Reference {
  Ld emitted[3];
  Ld transmittance;
};

// The defining integrals of a glow given as a function of x in [0, 1].
// cuts: where the glow jumps or kinks (ascending, in (0, 1)); the rule is
// applied between them only, where the glow is smooth (a Kronrod rule that
// straddles a jump can agree with its Gauss rule when the jump falls
// between their outermost nodes and the interval's end).
template <class GlowAt>
Reference reference(double length, const std::array<Ld, 4>& tau, OpticalModel model, const GlowAt& glowAt,
                    const std::vector<Ld>& cuts = {}) {
  const Ld L = length;
  const std::array<Ld, 4> m = powerCoefficients(tau);
  auto depth = [&](Ld x) {  // L int_0^x tau, term by term
    Ld sum = 0;
    for (size_t j = 0; j < 4; ++j) sum += m[j] * std::pow(x, Ld(j + 1)) / Ld(j + 1);
    return L * sum;
  };
  Reference r{};
  r.transmittance = model == OpticalModel::EmissionOnly ? 1 : std::exp(-depth(1));
  for (int ch = 0; ch < 3; ++ch) {
    if (model == OpticalModel::AbsorptionOnly) continue;
    auto f = [&](Ld x) {
      return glowAt(x, ch) * (model == OpticalModel::EmissionOnly ? Ld(1) : std::exp(-depth(x)));
    };
    if (cuts.empty()) {
      r.emitted[ch] = L * integrate(f, 0, 1, 1e-14L);
      continue;
    }
    // One budget for all the smooth parts, from the whole's scale.
    std::vector<Ld> ends{0};
    ends.insert(ends.end(), cuts.begin(), cuts.end());
    ends.push_back(1);
    Ld scale = 0, sum = 0;
    for (size_t k = 0; k + 1 < ends.size(); ++k) scale += gk15(f, ends[k], ends[k + 1]).value;
    for (size_t k = 0; k + 1 < ends.size(); ++k) sum += integrateOn(f, ends[k], ends[k + 1], 1e-14L * std::fabs(scale), 0);
    r.emitted[ch] = L * sum;
  }
  return r;
}

// The largest relative error a test saw, printed at its end (for docs/exact.md).
double gMaxRelative = 0;
struct ReportLargest : testing::EmptyTestEventListener {
  void OnTestStart(const testing::TestInfo&) override { gMaxRelative = 0; }
  void OnTestEnd(const testing::TestInfo& info) override {
    std::printf("%s: largest relative error %.3g\n", info.name(), gMaxRelative);
  }
};
const bool kReporting = [] {
  testing::UnitTest::GetInstance()->listeners().Append(new ReportLargest);
  return true;
}();

void expectRelative(double got, Ld want, const std::string& what) {
  const Ld floor = std::numeric_limits<double>::min();
  const double rel = double(std::fabs(Ld(got) - want) / std::max(std::fabs(want), floor));
  gMaxRelative = std::max(gMaxRelative, rel);
  EXPECT_LE(rel, 1e-9) << what << ": got " << got << " want " << double(want);
}

// A random non-negative cubic on [0, 1], Bernstein coefficients, of one of
// three kinds: coefficients in [0, 1] (a third of them zero); c (x - r)^2 (a + b x)
// (a double root inside, so some coefficients are negative); or one
// coefficient 1 and the rest 1e-3 (mass at one end or in the middle).
std::array<double, 4> randomCubic(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  std::array<double, 4> b{};
  switch (rng() % 3) {
    case 0:
      for (double& v : b) v = u(rng) < 0.3 ? 0.0 : u(rng);
      if (b == std::array<double, 4>{}) b[rng() % 4] = 1.0;  // not all zero
      break;
    case 1: {
      const double r = u(rng), a = 0.1 + u(rng), s = u(rng) < 0.5 ? -a * u(rng) : u(rng);
      const double m[4] = {r * r * a, r * r * s - 2 * r * a, a - 2 * r * s, s};  // power basis
      for (size_t k = 0; k < 4; ++k) {  // b_k = sum_{j <= k} C(k, j) / C(3, j) m_j
        const double w[4][4] = {{1, 0, 0, 0}, {1, 1.0 / 3, 0, 0}, {1, 2.0 / 3, 1.0 / 3, 0}, {1, 1, 1, 1}};
        for (size_t j = 0; j <= k; ++j) b[k] += w[k][j] * m[j];
      }
      break;
    }
    default: {
      const size_t peak = rng() % 4;
      for (size_t k = 0; k < 4; ++k) b[k] = k == peak ? 1.0 : 1e-3 * u(rng);
    }
  }
  return b;
}

std::string modelName(OpticalModel m) {
  return m == OpticalModel::AbsorptionEmission ? "absorption_emission"
         : m == OpticalModel::EmissionOnly      ? "emission_only"
                                                : "absorption_only";
}

class CubicPieceDepths : public testing::TestWithParam<double> {};

// Random cubic pieces whose optical depth is the parameter, every model and glow.
TEST_P(CubicPieceDepths, MatchTheDefiningIntegralsTo1e9Relative) {
  const double depth = GetParam();
  // Through int64_t: a seed below zero wraps (a negative double to unsigned is undefined).
  std::mt19937 rng(unsigned(int64_t(1000 * std::log10(depth) + 5000)));
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 24; ++trial) {
    CubicRayPiece p;
    p.length = std::pow(10.0, 3 * u(rng) - 1.5);
    const std::array<double, 4> shape = randomCubic(rng);
    const double mean = (shape[0] + shape[1] + shape[2] + shape[3]) / 4;
    for (size_t k = 0; k < 4; ++k) p.tau[k] = shape[k] * depth / (mean * p.length);
    for (int ch = 0; ch < 3; ++ch) {
      const std::array<double, 4> c = randomCubic(rng);
      for (size_t k = 0; k < 4; ++k) p.color[k][ch] = c[k];
    }
    std::array<Ld, 4> tau;
    for (size_t k = 0; k < 4; ++k) tau[k] = p.tau[k];
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder})
      for (OpticalModel model :
           {OpticalModel::AbsorptionEmission, OpticalModel::EmissionOnly, OpticalModel::AbsorptionOnly}) {
        const PieceLight got = integratePiece(p, model, glow);
        std::array<std::array<Ld, 4>, 3> color;
        for (int ch = 0; ch < 3; ++ch) {
          for (size_t k = 0; k < 4; ++k) color[size_t(ch)][k] = p.color[k][ch];
          color[size_t(ch)] = powerCoefficients(color[size_t(ch)]);
        }
        const std::array<Ld, 4> tauPower = powerCoefficients(tau);
        const Reference want = reference(p.length, tau, model, [&](Ld x, int ch) {
          const Ld kappa = power(color[size_t(ch)], x);
          return glow == Glow::WilliamsMax ? kappa * power(tauPower, x) : kappa;
        });
        const std::string what = "depth " + std::to_string(depth) + " trial " + std::to_string(trial) + " " +
                                 modelName(model) + (glow == Glow::WilliamsMax ? " williams_max" : " wvg");
        expectRelative(got.transmittance, want.transmittance, what + " transmittance");
        for (int ch = 0; ch < 3; ++ch) expectRelative(got.emitted[ch], want.emitted[ch], what + " emitted");
      }
  }
}

INSTANTIATE_TEST_SUITE_P(Depths, CubicPieceDepths,
                         testing::Values(1e-8, 5e-5, 5e-4, 0.01, 0.1, 0.2, 0.4, 0.8, 1.0, 3.0, 12.0, 60.0, 300.0),
                         [](const testing::TestParamInfo<double>& info) {
                           std::string s = std::to_string(info.param);
                           for (char& c : s)
                             if (c == '.') c = '_';
                           return "depth_" + s;
                         });

// The glow of overlapping grids: any non-negative sextic, not a product.
TEST(CubicPiece, ArbitrarySexticGlowMatchesTheDefiningIntegral) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    CubicGlowPiece p;
    p.length = 0.5 + u(rng);
    const double depth = std::pow(10.0, 5 * u(rng) - 3);
    const std::array<double, 4> shape = randomCubic(rng);
    const double mean = (shape[0] + shape[1] + shape[2] + shape[3]) / 4;
    std::array<Ld, 4> tau;
    for (size_t k = 0; k < 4; ++k) tau[k] = p.tau[k] = shape[k] * depth / (mean * p.length);
    for (auto& g : p.glow) g = glm::dvec3(u(rng), u(rng) < 0.3 ? 0.0 : u(rng), 2 * u(rng));
    const PieceLight got = integrateGlowPiece(p, OpticalModel::AbsorptionEmission);
    std::array<std::array<Ld, 7>, 3> glow;
    for (int ch = 0; ch < 3; ++ch) {
      for (size_t k = 0; k < 7; ++k) glow[size_t(ch)][k] = p.glow[k][ch];
      glow[size_t(ch)] = powerCoefficients(glow[size_t(ch)]);
    }
    const Reference want = reference(p.length, tau, OpticalModel::AbsorptionEmission,
                                     [&](Ld x, int ch) { return power(glow[size_t(ch)], x); });
    expectRelative(got.transmittance, want.transmittance, "sextic transmittance");
    for (int ch = 0; ch < 3; ++ch) expectRelative(got.emitted[ch], want.emitted[ch], "sextic emitted");
  }
}

// A linear piece written as a cubic gives the closed form of optics.h.
TEST(CubicPiece, LinearPiecesAgreeWithTheClosedForms) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 200; ++trial) {
    RayPiece lin;
    lin.length = 0.1 + 3 * u(rng);
    lin.tauFront = std::pow(10.0, 5 * u(rng) - 4);
    lin.tauBack = u(rng) < 0.2 ? lin.tauFront : std::pow(10.0, 5 * u(rng) - 4);
    lin.colorFront = {u(rng), u(rng), u(rng)};
    lin.colorBack = {u(rng), u(rng), u(rng)};
    CubicRayPiece cub;
    cub.length = lin.length;
    cub.tau = bernstein::elevate<4>(bernstein::Poly<double, 2>{lin.tauFront, lin.tauBack});
    cub.color = bernstein::elevate<4>(bernstein::Poly<glm::dvec3, 2>{lin.colorFront, lin.colorBack});
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      const PieceLight a = integratePiece(lin, OpticalModel::AbsorptionEmission, glow);
      const PieceLight b = integratePiece(cub, OpticalModel::AbsorptionEmission, glow);
      EXPECT_NEAR(b.transmittance / a.transmittance, 1.0, 1e-13);
      for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(b.emitted[ch] / a.emitted[ch], 1.0, 1e-11) << trial;
    }
  }
}

// A shaded glow: the lighting factor of a quadratic gradient lit by a
// directional and a point light, two-sided, with a gradient floor, written
// out here in long double (specs/README.md's formulas: D = k_a A + k_d
// sum C max(0, n.L), S = k_s sum C [n.L > 0] max(0, R.V)^p; the glow
// g D + tau S, g where |grad| <= floor), against integrateGlowFunction with
// the cuts shadingBreaks gives.
class ShadedPieceDepths : public testing::TestWithParam<double> {};

TEST_P(ShadedPieceDepths, MatchTheDefiningIntegralTo1e9Relative) {
  const double depth = GetParam();
  std::mt19937 rng(unsigned(int64_t(1000 * std::log10(depth) + 77)));  // wraps below zero, as above
  std::uniform_real_distribution<double> u(0, 1), s(-1, 1);
  using V3 = std::array<Ld, 3>;
  auto dotL = [](const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  for (int trial = 0; trial < 12; ++trial) {
    LightingSpec spec;
    spec.model = "phong";
    spec.ambient = {0.1, 0.2, 0.3};
    spec.material = {0.5, 0.8, 0.6, 1 + 20 * u(rng)};
    spec.gradient_floor = 0.3;
    spec.lights = {{"directional", {s(rng), s(rng), -1}, {1, 0.9, 0.8}}, {"point", {s(rng), s(rng), 0.5}, {0.5, 0.5, 1}}};
    const glm::dvec3 toEye = glm::normalize(glm::dvec3(s(rng), s(rng), 2));
    const Illumination il = illuminationOf(spec, toEye);
    const bernstein::Poly<glm::dvec3, 3> grad{glm::dvec3(s(rng), s(rng), s(rng)), glm::dvec3(s(rng), s(rng), s(rng)),
                                              glm::dvec3(s(rng), s(rng), s(rng))};
    const glm::dvec3 p0(s(rng), s(rng), -1), p1(s(rng), s(rng), -2);
    CubicRayPiece p;
    p.length = 0.5 + u(rng);
    const std::array<double, 4> shape = randomCubic(rng);
    const double mean = (shape[0] + shape[1] + shape[2] + shape[3]) / 4;
    for (size_t k = 0; k < 4; ++k) p.tau[k] = shape[k] * depth / (mean * p.length);
    for (size_t k = 0; k < 4; ++k) p.color[k] = {u(rng), u(rng), u(rng)};
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      std::vector<double> cuts;
      shadingBreaks(il, grad, p0, p1, toEye, cuts);
      glm::dvec3 bound(0.0);
      for (size_t k = 0; k < 4; ++k) bound = glm::max(bound, p.color[k] * (glow == Glow::WilliamsMax ? 40 * depth : 1.0));
      bound = bound * 3.0 + glm::dvec3(10 * depth);
      const PieceLight got = integrateGlowFunction(p.length, p.tau, bound, cuts, OpticalModel::AbsorptionEmission, [&](double x) {
        const double tauX = bernstein::evaluate(p.tau, x);
        const glm::dvec3 c = bernstein::evaluate(p.color, x), g = glow == Glow::WilliamsMax ? c * tauX : c;
        const std::optional<glm::dvec3> n = gradientNormal(bernstein::evaluate(grad, x), il.gradientFloor);
        if (!n) return g;
        const LightFactors f = lightFactors(il, *n, p0 + x * (p1 - p0), toEye);
        return g * f.diffuse + tauX * f.specular;
      });
      std::array<Ld, 4> tau;
      for (size_t k = 0; k < 4; ++k) tau[k] = p.tau[k];
      const std::array<Ld, 4> tauPower = powerCoefficients(tau);
      std::array<std::array<Ld, 4>, 3> color;
      for (int ch = 0; ch < 3; ++ch) {
        for (size_t k = 0; k < 4; ++k) color[size_t(ch)][k] = p.color[k][ch];
        color[size_t(ch)] = powerCoefficients(color[size_t(ch)]);
      }
      // The gradient, the two-sided normal and the unit vector toward light l at x, in long double.
      const V3 v{toEye.x, toEye.y, toEye.z};
      auto gradientAt = [&](Ld x) {
        V3 gr;
        for (int a = 0; a < 3; ++a)
          gr[size_t(a)] = (1 - x) * (1 - x) * Ld(grad[0][a]) + 2 * x * (1 - x) * Ld(grad[1][a]) + x * x * Ld(grad[2][a]);
        return gr;
      };
      auto normalOf = [&](const V3& gr) {
        const Ld len = std::sqrt(dotL(gr, gr));
        V3 n{-gr[0] / len, -gr[1] / len, -gr[2] / len};
        if (dotL(n, v) < 0) n = {-n[0], -n[1], -n[2]};  // two-sided
        return n;
      };
      auto towardLight = [&](size_t l, Ld x) {
        if (l == 0) {
          const glm::dvec3 dir = glm::normalize(spec.lights[0].position_or_direction);
          return V3{-Ld(dir.x), -Ld(dir.y), -Ld(dir.z)};
        }
        const glm::dvec3 P = spec.lights[1].position_or_direction;
        V3 L{Ld(P.x) - (Ld(p0.x) + x * (Ld(p1.x) - Ld(p0.x))), Ld(P.y) - (Ld(p0.y) + x * (Ld(p1.y) - Ld(p0.y))),
             Ld(P.z) - (Ld(p0.z) + x * (Ld(p1.z) - Ld(p0.z)))};
        const Ld ll = std::sqrt(dotL(L, L));
        return V3{L[0] / ll, L[1] / ll, L[2] / ll};
      };
      auto reflectedDotV = [&](const V3& n, const V3& L, Ld nl) {
        return dotL(V3{2 * nl * n[0] - L[0], 2 * nl * n[1] - L[1], 2 * nl * n[2] - L[2]}, v);
      };
      auto wantAt = [&](Ld x, int ch) {
        const Ld tauX = power(tauPower, x), c = power(color[size_t(ch)], x);
        const Ld g = glow == Glow::WilliamsMax ? c * tauX : c;
        const V3 gr = gradientAt(x);
        if (!(std::sqrt(dotL(gr, gr)) > Ld(0.3))) return g;
        const V3 n = normalOf(gr);
        Ld d = Ld(0.5) * Ld(spec.ambient[ch]), sp = 0;
        for (size_t l = 0; l < 2; ++l) {
          const V3 L = towardLight(l, x);
          const Ld nl = dotL(n, L), color = Ld(spec.lights[l].color[ch]);
          if (!(nl > 0)) continue;
          d += Ld(0.8) * nl * color;
          const Ld rv = reflectedDotV(n, L, nl);
          if (rv > 0) sp += Ld(0.6) * std::pow(rv, Ld(spec.material.specular_power)) * color;
        }
        return g * d + tauX * sp;
      };
      // Where that glow jumps or kinks, found here from its own terms: the
      // zeros of g.V (the two-sided turn), |g| - floor, n.L and R.V of each
      // light, located by sampling 20000 points and bisecting in long
      // double (not by shadingBreaks).
      auto terms = [&](Ld x) {
        const V3 gr = gradientAt(x);
        std::array<Ld, 6> f{dotL(gr, v), std::sqrt(dotL(gr, gr)) - Ld(0.3)};
        const V3 n = normalOf(gr);
        for (size_t l = 0; l < 2; ++l) {
          const V3 L = towardLight(l, x);
          const Ld nl = dotL(n, L);
          f[2 + 2 * l] = nl;
          f[3 + 2 * l] = reflectedDotV(n, L, nl);
        }
        return f;
      };
      std::vector<Ld> jumps;
      const int samples = 20000;
      std::array<Ld, 6> before = terms(0);
      for (int i = 1; i <= samples; ++i) {
        const Ld x = Ld(i) / samples;
        const std::array<Ld, 6> now = terms(x);
        for (size_t k = 0; k < now.size(); ++k) {
          if ((before[k] < 0) == (now[k] < 0)) continue;
          Ld lo = Ld(i - 1) / samples, hi = x;
          for (int it = 0; it < 80; ++it) {
            const Ld mid = (lo + hi) / 2;
            ((terms(mid)[k] < 0) == (before[k] < 0) ? lo : hi) = mid;
          }
          jumps.push_back(lo);
        }
        before = now;
      }
      std::sort(jumps.begin(), jumps.end());
      const Reference want = reference(p.length, tau, OpticalModel::AbsorptionEmission, wantAt, jumps);
      const std::string what = "shaded depth " + std::to_string(depth) + " trial " + std::to_string(trial) +
                               (glow == Glow::WilliamsMax ? " williams_max" : " wvg");
      expectRelative(got.transmittance, want.transmittance, what + " transmittance");
      for (int ch = 0; ch < 3; ++ch) expectRelative(got.emitted[ch], want.emitted[ch], what + " emitted");
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Depths, ShadedPieceDepths, testing::Values(1e-6, 0.01, 0.5, 2.0, 30.0),
                         [](const testing::TestParamInfo<double>& info) {
                           std::string s = std::to_string(info.param);
                           for (char& c : s)
                             if (c == '.') c = '_';
                           return "depth_" + s;
                         });

TEST(CubicPiece, EmptyAndZeroLengthPieces) {
  CubicRayPiece p;
  p.length = 2.0;
  const PieceLight clear = integratePiece(p, OpticalModel::AbsorptionEmission, Glow::WilliamsMax);
  EXPECT_EQ(clear.transmittance, 1.0);
  EXPECT_EQ(clear.emitted, glm::dvec3(0.0));
  p.length = 0.0;
  p.tau = {1, 2, 3, 4};
  const PieceLight none = integratePiece(p, OpticalModel::AbsorptionEmission, Glow::WilliamsMax);
  EXPECT_EQ(none.transmittance, 1.0);
}

}  // namespace
}  // namespace vkvr
