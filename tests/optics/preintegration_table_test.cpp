// The pre-integration table (renderer/optics/preintegration_table.h) against
// independent answers: the closed form of a constant transfer function
// (williams_max: kappa (1 - e^{-tau L}); wilhelms_van_gelder: c (1 - e^{-tau L}) / tau),
// a fine front-to-back march of the defining integral that evaluates the
// transfer function pointwise (no breakpoint splitting, no optics.cpp), and
// the interpolation error of lookups between the nodes as N grows.
#include "optics/preintegration_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

namespace vkvr {
namespace {

TransferPoint point(double s, glm::dvec3 c, double tau) {
  TransferPoint p;
  p.s = s;
  p.color = c;
  p.extinction = tau;
  return p;
}

// Breakpoints inside the scalar range, one a discontinuity (as tests/vk's bending scene).
TransferFunction bendingTransfer() {
  TransferFunctionSpec s;
  s.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5), point(0.55, {0.2, 0.9, 0.3}, 0.4),
              point(0.55, {1.0, 1.0, 0.2}, 1.2), point(0.8, {0.5, 0.1, 0.6}, 3.0)};
  return TransferFunction(s);
}

// E = int_0^L g(u) exp(-int_0^u tau) du, T = exp(-int_0^L tau), s linear in u
// from the front: steps of constant (midpoint) tau and glow, each integrated
// in closed form. Error O(h^2) per step where the TF is smooth, O(h) at the
// one step holding a discontinuity.
glm::dvec4 march(const TransferFunction& tf, Glow glow, double sf, double sb, double L, int steps = 200000) {
  glm::dvec3 e(0.0);
  double t = 1.0;
  const double h = L / steps;
  for (int i = 0; i < steps; ++i) {
    const double s = sf + (sb - sf) * ((i + 0.5) / steps);
    const TransferSample v = tf.evaluate(s);
    const double x = v.extinction * h, att = std::exp(-x);
    const double oneMinus = x < 1e-8 ? h * (1 - 0.5 * x) : (1 - att) / v.extinction;  // int_0^h e^{-tau u} du
    const glm::dvec3 g = glow == Glow::WilliamsMax ? v.color * v.extinction : v.color;
    e += t * g * oneMinus;
    t *= att;
  }
  return glm::dvec4(e, t);
}

TEST(PreintegrationTable, ConstantTransferFunctionIsTheClosedForm) {
  const glm::dvec3 c(0.8, 0.5, 0.2);
  const double tau = 1.7;
  TransferFunctionSpec spec;
  spec.points = {point(0.0, c, tau), point(1.0, c, tau)};
  const TransferFunction tf(spec);
  for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
    const int n = 5;
    const PreintegrationTable t = buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, glow, -0.5, 1.5, 2.0, n);
    for (int k = 0; k < n; ++k)
      for (int b = 0; b < n; ++b)
        for (int f = 0; f < n; ++f) {
          const double L = 2.0 * k / (n - 1), T = std::exp(-tau * L);
          const glm::vec4 e = t.entries[t.index(f, b, k)];
          const glm::dvec3 expect = (glow == Glow::WilliamsMax ? c : c / tau) * (1 - T);
          for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(e[ch], expect[ch], 1e-6 * (1 + expect[ch])) << f << b << k;
          EXPECT_NEAR(e.a, T, 1e-7) << f << b << k;
        }
  }
}

TEST(PreintegrationTable, EntriesAreTheSegmentIntegral) {
  const TransferFunction tf = bendingTransfer();
  const int n = 9;
  const double sMin = 0.1, sMax = 0.9, lMax = 1.5;
  for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
    const PreintegrationTable t = buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, glow, sMin, sMax, lMax, n);
    double worst = 0;
    // Nodes crossing the discontinuity at 0.55, equal ends, both orders, several lengths.
    const int nodes[][3] = {{0, 8, 8}, {8, 0, 8}, {3, 5, 4}, {5, 3, 2}, {4, 4, 8}, {1, 7, 1}, {6, 2, 6}, {2, 2, 0}};
    for (const auto& nd : nodes) {
      const double sf = sMin + (sMax - sMin) * nd[0] / (n - 1), sb = sMin + (sMax - sMin) * nd[1] / (n - 1);
      const double L = lMax * nd[2] / (n - 1);
      const glm::dvec4 ref = L > 0 ? march(tf, glow, sf, sb, L) : glm::dvec4(0, 0, 0, 1);
      const glm::vec4 e = t.entries[t.index(nd[0], nd[1], nd[2])];
      for (int ch = 0; ch < 4; ++ch) {
        worst = std::max(worst, std::fabs(e[ch] - ref[ch]));
        EXPECT_NEAR(e[ch], ref[ch], 2e-5) << "node " << nd[0] << "," << nd[1] << "," << nd[2] << " channel " << ch;
      }
    }
    std::printf("glow %d: table entries vs march, worst abs difference %.3g\n", int(glow), worst);
  }
}

struct LookupError {
  double max = 0, mean = 0;
};
// |lookup - segmentLight| over random points between the nodes (all four channels).
LookupError interpolationError(const TransferFunction& tf, int n) {
  const double sMin = 0.1, sMax = 0.9, lMax = 1.5;
  const PreintegrationTable t =
      buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, Glow::WilliamsMax, sMin, sMax, lMax, n);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> s(sMin, sMax), len(0.0, lMax);
  LookupError err;
  const int samples = 4000;
  for (int i = 0; i < samples; ++i) {
    const double sf = s(rng), sb = s(rng), L = len(rng);
    const glm::dvec4 got = t.lookup(sf, sb, L);
    const PieceLight ref = segmentLight(tf, OpticalModel::AbsorptionEmission, Glow::WilliamsMax, sf, sb, L);
    const glm::dvec4 want(ref.emitted, ref.transmittance);
    for (int ch = 0; ch < 4; ++ch) {
      const double e = std::fabs(got[ch] - want[ch]);
      err.max = std::max(err.max, e);
      err.mean += e / (4.0 * samples);
    }
  }
  return err;
}

TEST(PreintegrationTable, InterpolationErrorShrinksWithN) {
  // Smooth (one linear piece over the range): trilinear error is O(h^2).
  TransferFunctionSpec smoothSpec;
  smoothSpec.points = {point(0.0, {0.1, 0.8, 0.3}, 0.3), point(1.0, {0.9, 0.2, 0.5}, 4.0)};
  // Continuous with breakpoints: the entries have kinks where a segment end
  // crosses one, so the error there is O(h).
  TransferFunctionSpec kinkedSpec;
  kinkedSpec.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5),
                       point(0.55, {0.2, 0.9, 0.3}, 0.4), point(0.8, {0.5, 0.1, 0.6}, 3.0)};
  const TransferFunction smooth(smoothSpec), kinked(kinkedSpec);
  // (At N = 8 and 16 the nodes' luck against the breakpoints dominates: the
  // kinked error is not monotone there.)
  LookupError previousSmooth, previousKinked, kinked8;
  for (int n : {8, 16, 32, 64}) {
    const LookupError es = interpolationError(smooth, n), ek = interpolationError(kinked, n);
    std::printf("N=%d: max lookup error smooth TF %.3g, kinked TF %.3g\n", n, es.max, ek.max);
    if (n > 8) {
      EXPECT_LT(es.max, previousSmooth.max / 3) << "N=" << n;  // ~4x per halving of h
    }
    if (n == 8) kinked8 = ek;
    if (n == 64) {
      EXPECT_LT(ek.max, previousKinked.max / 2);
      EXPECT_LT(ek.max, kinked8.max / 4);
    }
    previousSmooth = es;
    previousKinked = ek;
  }
  // A discontinuity: the entries with both ends near it jump from one side's
  // colour to the other's across the diagonal s_f = s_b, so the largest error
  // does not vanish with N (near that diagonal no table resolves it); the
  // region it covers shrinks, and with it the mean.
  const TransferFunction bending = bendingTransfer();
  const LookupError e8 = interpolationError(bending, 8), e64 = interpolationError(bending, 64);
  std::printf("TF with a discontinuity: mean lookup error N=8 %.3g, N=64 %.3g (max %.3g, %.3g)\n", e8.mean, e64.mean,
              e8.max, e64.max);
  EXPECT_LT(e64.mean, e8.mean / 8);
}

TEST(PreintegrationTable, LookupAtNodesAndClamping) {
  const TransferFunction tf = bendingTransfer();
  const PreintegrationTable t =
      buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, Glow::WilliamsMax, 0.0, 1.0, 2.0, 5);
  const glm::vec4 e = t.entries[t.index(1, 3, 2)];
  const glm::dvec4 at = t.lookup(0.25, 0.75, 1.0);
  for (int ch = 0; ch < 4; ++ch) EXPECT_DOUBLE_EQ(at[ch], double(e[ch]));
  // Outside the axes: the nearest face.
  const glm::dvec4 clamped = t.lookup(-3.0, 0.75, 9.0), face = t.lookup(0.0, 0.75, 2.0);
  for (int ch = 0; ch < 4; ++ch) EXPECT_DOUBLE_EQ(clamped[ch], face[ch]);
  const glm::dvec4 zero = t.lookup(0.3, 0.6, 0.0);
  EXPECT_EQ(zero, glm::dvec4(0, 0, 0, 1));
  EXPECT_THROW(buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, Glow::WilliamsMax, 0, 1, 1, 1), std::invalid_argument);
  EXPECT_THROW(buildPreintegrationTable(tf, OpticalModel::AbsorptionEmission, Glow::WilliamsMax, 0, 1, 1, 129), std::invalid_argument);
}

}  // namespace
}  // namespace vkvr
