// One trilinear cell along a ray, against answers computed here:
//  - the cubic s(x) against the trilinear interpolant evaluated directly;
//  - the breakpoint cuts against the definition (s = s_b there, and every
//    sign change of s - s_b seen by dense sampling has its cut), on random
//    cells and on constructed double roots, tangencies, inflections at a
//    breakpoint and roots on the cell walls;
//  - the pieces: on each, tau and colour equal the table at s(x);
//  - the cell's light against the defining integral in long double: s by
//    direct interpolation, the table by TransferFunction::evaluate, cut
//    where dense sampling and bisection find s - s_b changing sign, each
//    smooth part integrated by adaptive Gauss-Kronrod (gauss_kronrod.h).
#include "optics/trilinear_cell.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "optics/gauss_kronrod.h"

namespace vkvr {
namespace {

using namespace testing_reference;

// f(u) with the corner weights written out.
double trilinear(const std::array<double, 8>& f, const glm::dvec3& u) {
  double s = 0;
  for (int c = 0; c < 8; ++c) {
    const double wx = c & 1 ? u.x : 1 - u.x, wy = c & 2 ? u.y : 1 - u.y, wz = c & 4 ? u.z : 1 - u.z;
    s += f[size_t(c)] * wx * wy * wz;
  }
  return s;
}

double along(const TrilinearSegment& seg, double x) { return trilinear(seg.corner, seg.entry + x * (seg.exit - seg.entry)); }

TrilinearSegment randomSegment(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  TrilinearSegment seg;
  for (double& v : seg.corner) v = 2 * u(rng) - 0.5;
  seg.entry = {u(rng), u(rng), u(rng)};
  seg.exit = {u(rng), u(rng), u(rng)};
  seg.entry[rng() % 3] = 0.0;  // on a wall, as a walk gives it
  seg.length = 0.2 + 2 * u(rng);
  return seg;
}

TransferFunctionSpec discontinuousTable() {
  TransferFunctionSpec t;
  t.points = {{-0.2, {0.9, 0.1, 0.2}, 0.3},
              {0.3, {0.2, 0.8, 0.4}, 1.5},
              {0.3, {0.6, 0.3, 0.9}, 0.2},
              {0.7, {0.1, 0.5, 0.7}, 2.5},
              {1.1, {0.7, 0.7, 0.1}, 0.8}};
  return t;
}

TEST(TrilinearCell, ScalarAlongTheSegmentIsTheTrilinearInterpolant) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const TrilinearSegment seg = randomSegment(rng);
    const auto s = scalarAlong(seg);
    for (double x = 0; x <= 1; x += 1.0 / 32) EXPECT_NEAR(bernstein::evaluate(s, x), along(seg, x), 1e-14);
  }
}

// Sign changes of s - c seen on a fine grid, for comparing counts.
int signChanges(const bernstein::Poly<double, 4>& s, double c) {
  int n = 0;
  double prev = s[0] - c;
  for (int i = 1; i <= 4096; ++i) {
    const double v = bernstein::evaluate(s, i / 4096.0) - c;
    if ((prev < 0 && v > 0) || (prev > 0 && v < 0)) ++n;
    if (v != 0) prev = v;
  }
  return n;
}

TEST(TrilinearCell, CutsAreTheRootsOfEveryBreakpoint) {
  const TransferFunction tf(discontinuousTable());
  std::mt19937 rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    const TrilinearSegment seg = randomSegment(rng);
    const auto s = scalarAlong(seg);
    std::vector<double> cuts;
    breakpointCuts(s, tf, cuts);
    EXPECT_TRUE(std::is_sorted(cuts.begin(), cuts.end()));
    int expected = 0;
    for (double c : tf.breakpoints()) expected += signChanges(s, c);
    EXPECT_EQ(int(cuts.size()), expected) << "trial " << trial;
    for (double x : cuts) {
      EXPECT_GT(x, 0.0);
      EXPECT_LT(x, 1.0);
      double nearest = INFINITY;
      for (double c : tf.breakpoints()) nearest = std::min(nearest, std::fabs(bernstein::evaluate(s, x) - c));
      EXPECT_LT(nearest, 1e-14) << "cut at " << x << " is no root";
    }
  }
}

// Constructed cubics with dyadic Bernstein coefficients, so that a double
// root, a tangency or an inflection lands exactly on a breakpoint.
TEST(TrilinearCell, DoubleRootsTangenciesInflectionsAndWallRoots) {
  TransferFunctionSpec spec;
  spec.points = {{0.1875, {1, 0, 0}, 1.0}, {0.3, {0, 1, 0}, 2.0}, {0.5, {0, 0, 1}, 3.0}, {0.5, {1, 1, 1}, 9.0}};
  const TransferFunction tf(spec);
  std::vector<double> cuts;
  auto cutsOf = [&](const bernstein::Poly<double, 4>& b) {
    cuts.clear();
    breakpointCuts(b, tf, cuts);
    return cuts;
  };
  // s = 0.75 ((1-x)^3 + x^3) has its minimum 0.1875 at x = 0.5: it touches
  // that breakpoint there (a tangency, a double root of s - s_b): a cut at
  // 0.5, between the two crossings each of 0.3 and 0.5, symmetric about it.
  auto c = cutsOf({0.75, 0, 0, 0.75});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(c[2], 0.5);
  EXPECT_NEAR(c[0] + c[4], 1.0, 1e-15);
  EXPECT_NEAR(c[1] + c[3], 1.0, 1e-15);
  // s = 0.5 + 2 (x - 1/2)^3: a triple root of s - 0.5 at an inflection with
  // zero slope, which separates the table's two sides of its jump (and one
  // ordinary crossing of 0.3 before it).
  c = cutsOf({0.25, 0.75, 0.25, 0.75});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_NEAR(0.5 + 2 * std::pow(c[0] - 0.5, 3), 0.3, 1e-15);
  EXPECT_EQ(c[1], 0.5);
  // Two roots of s - 0.3 1e-4 apart, s = 0.3 + (x - 0.4)(x - 0.4001) (and
  // one crossing of 0.5 near the back).
  const double m0 = 0.3 + 0.4 * 0.4001, m1 = -0.8001, m2 = 1;
  c = cutsOf({m0, m0 + m1 / 3, m0 + 2 * m1 / 3 + m2 / 3, m0 + m1 + m2});
  ASSERT_EQ(c.size(), 3u);
  EXPECT_NEAR(c[0], 0.4, 1e-12);
  EXPECT_NEAR(c[1], 0.4001, 1e-12);
  // A breakpoint at each wall, linear between: nothing to cut.
  EXPECT_TRUE(cutsOf({0.3, 0.3 + 0.2 / 3, 0.3 + 0.4 / 3, 0.5}).empty());
  // Constant exactly at the jump: no cut, and the entry above governs.
  EXPECT_TRUE(cutsOf({0.5, 0.5, 0.5, 0.5}).empty());
  EXPECT_EQ(tf.affineAt(0.5).at.extinction, 9.0);
}

// The inflection above, along a cell's main diagonal (corners 1/4 at
// (0,0,0), 3/4 with one coordinate 1, 1/4 with two, 3/4 at (1,1,1) give
// exactly those Bernstein coefficients), under a table with a jump at 0.5:
// below it tau = 6 s, above it 9. Each side of x = 1/2 must take its own
// side of the jump; the optical depth is then, written out,
//   int_0^{1/2} (3 + 12 (x - 1/2)^3) dx + 9/2 = 3/2 - 12/64 + 9/2.
TEST(TrilinearCell, EachSideOfAnInflectionAtAJumpTakesItsOwnTablePiece) {
  TransferFunctionSpec spec;
  spec.points = {{0.0, {0, 0, 0}, 0.0}, {0.5, {0, 0, 0}, 3.0}, {0.5, {0, 0, 0}, 9.0}, {1.0, {0, 0, 0}, 9.0}};
  const TransferFunction tf(spec);
  TrilinearSegment seg;
  seg.corner = {0.25, 0.75, 0.75, 0.25, 0.75, 0.25, 0.25, 0.75};
  seg.entry = {0, 0, 0};
  seg.exit = {1, 1, 1};
  seg.length = 1;
  EXPECT_EQ(scalarAlong(seg), (bernstein::Poly<double, 4>{0.25, 0.75, 0.25, 0.75}));
  std::vector<double> cuts;
  const PieceLight light = integrateTrilinearSegment(seg, tf, OpticalModel::AbsorptionOnly, Glow::WilliamsMax, cuts);
  EXPECT_NEAR(light.transmittance / std::exp(-(1.5 - 12.0 / 64 + 4.5)), 1.0, 1e-14);
}

TEST(TrilinearCell, PiecesTileTheSegmentAndCarryTheTable) {
  const TransferFunction tf(discontinuousTable());
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    const TrilinearSegment seg = randomSegment(rng);
    std::vector<double> cuts;
    std::vector<CellPiece> pieces;
    cellPieces(seg, tf, cuts, pieces);
    ASSERT_FALSE(pieces.empty());
    EXPECT_EQ(pieces.front().x0, 0.0);
    EXPECT_EQ(pieces.back().x1, 1.0);
    double length = 0;
    for (size_t i = 0; i < pieces.size(); ++i) {
      const CellPiece& p = pieces[i];
      if (i > 0) {
        EXPECT_EQ(p.x0, pieces[i - 1].x1);
      }
      length += p.piece.length;
      for (double y : {0.1, 0.5, 0.9}) {
        const TransferSample want = tf.evaluate(along(seg, p.x0 + y * (p.x1 - p.x0)));
        EXPECT_NEAR(bernstein::evaluate(p.piece.tau, y), want.extinction, 1e-12);
        for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(bernstein::evaluate(p.piece.color, y)[ch], want.color[ch], 1e-12);
      }
    }
    EXPECT_NEAR(length, seg.length, 1e-14);
  }
}

// The cell's light from its definition, in long double.
PieceLight referenceLight(const TrilinearSegment& seg, const TransferFunction& tf, OpticalModel model, Glow glow) {
  std::vector<Ld> cuts = {0};
  const int n = 2048;
  for (double c : tf.breakpoints()) {
    for (int i = 0; i < n; ++i) {
      Ld a = Ld(i) / n, b = Ld(i + 1) / n;
      const bool lowA = along(seg, double(a)) < c, lowB = along(seg, double(b)) < c;
      if (lowA == lowB) continue;
      for (int it = 0; it < 60; ++it) {
        const Ld m = (a + b) / 2;
        ((along(seg, double(m)) < c) == lowA ? a : b) = m;
      }
      cuts.push_back((a + b) / 2);
    }
  }
  cuts.push_back(1);
  std::sort(cuts.begin(), cuts.end());
  const Ld L = seg.length;
  PieceLight light;
  Ld depth = 0, emitted[3] = {0, 0, 0};
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    const Ld a = cuts[k], b = cuts[k + 1];
    if (!(b > a)) continue;
    // Inside a part s crosses no breakpoint, so the table's value at s(x) is
    // smooth there (the quadrature nodes lie strictly inside).
    auto tauAt = [&](Ld x) { return Ld(tf.evaluate(along(seg, double(x))).extinction); };
    auto depthTo = [&](Ld x) { return x == a ? Ld(0) : L * gk15(tauAt, a, x).value; };
    for (int ch = 0; ch < 3; ++ch) {
      if (model == OpticalModel::AbsorptionOnly) continue;
      auto f = [&](Ld x) {
        const TransferSample m = tf.evaluate(along(seg, double(x)));
        const Ld g = glow == Glow::WilliamsMax ? Ld(m.color[ch]) * m.extinction : Ld(m.color[ch]);
        return g * (model == OpticalModel::EmissionOnly ? Ld(1) : std::exp(-depth - depthTo(x)));
      };
      emitted[ch] += L * integrate(f, a, b, 1e-14L);
    }
    if (model != OpticalModel::EmissionOnly) depth += depthTo(b);
  }
  light.transmittance = double(std::exp(-depth));
  light.emitted = {double(emitted[0]), double(emitted[1]), double(emitted[2])};
  return light;
}

TEST(TrilinearCell, LightMatchesTheDefiningIntegralForEveryModelAndGlow) {
  const TransferFunction tf(discontinuousTable());
  std::mt19937 rng(4);
  double worst = 0;
  std::vector<double> cuts;
  for (int trial = 0; trial < 30; ++trial) {
    TrilinearSegment seg = randomSegment(rng);
    seg.length *= trial % 3 == 0 ? 10 : 1;  // some optically thick cells
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder})
      for (OpticalModel model :
           {OpticalModel::AbsorptionEmission, OpticalModel::EmissionOnly, OpticalModel::AbsorptionOnly}) {
        const PieceLight got = integrateTrilinearSegment(seg, tf, model, glow, cuts);
        const PieceLight want = referenceLight(seg, tf, model, glow);
        auto rel = [](double a, double b) { return b == 0 ? std::fabs(a) : std::fabs(a - b) / std::fabs(b); };
        worst = std::max(worst, rel(got.transmittance, want.transmittance));
        for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, rel(got.emitted[ch], want.emitted[ch]));
        EXPECT_LE(rel(got.transmittance, want.transmittance), 1e-9) << "trial " << trial;
        for (int ch = 0; ch < 3; ++ch) EXPECT_LE(rel(got.emitted[ch], want.emitted[ch]), 1e-9) << "trial " << trial;
      }
  }
  std::printf("largest relative error of a cell's light: %.3g\n", worst);
}

}  // namespace
}  // namespace vkvr
