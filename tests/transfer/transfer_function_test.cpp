// The paper's table semantics (Williams & Uselton 1996, Section 3), checked on
// hand-computed values.
#include "transfer/transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vkvr {
namespace {

TransferFunctionSpec table(std::initializer_list<TransferPoint> points) {
  TransferFunctionSpec t;
  t.points = points;
  return t;
}

// 0: red, tau 1; ramp to 1: green, tau 3; discontinuity at 1 to blue, tau 10; flat to 2.
const TransferFunctionSpec kTable = table({{0.0, {1, 0, 0}, 1.0},
                                           {1.0, {0, 1, 0}, 3.0},
                                           {1.0, {0, 0, 1}, 10.0},
                                           {2.0, {0, 0, 1}, 10.0}});

TEST(TransferFunction, ClampsOutsideTheTableAndInterpolatesInside) {
  const TransferFunction tf(kTable);
  EXPECT_EQ(tf.evaluate(-5).color, glm::dvec3(1, 0, 0));
  EXPECT_EQ(tf.evaluate(-5).extinction, 1.0);
  EXPECT_EQ(tf.evaluate(7).extinction, 10.0);
  const TransferSample q = tf.evaluate(0.25);
  EXPECT_DOUBLE_EQ(q.extinction, 1.5);
  EXPECT_DOUBLE_EQ(q.color.r, 0.75);
  EXPECT_DOUBLE_EQ(q.color.g, 0.25);
}

TEST(TransferFunction, DiscontinuityIsContinuousFromAbove) {
  const TransferFunction tf(kTable);
  EXPECT_EQ(tf.evaluate(1.0).extinction, 10.0);
  EXPECT_EQ(tf.evaluate(std::nextafter(1.0, 0.0)).color.g, std::nextafter(1.0, 0.0));
}

TEST(TransferFunction, PieceEndsAreOneSidedAtADiscontinuity) {
  const TransferFunction tf(kTable);
  const auto below = tf.evaluatePiece(0.5, 1.0);  // ends on the discontinuity from below
  EXPECT_DOUBLE_EQ(below.atHi.extinction, 3.0);
  EXPECT_DOUBLE_EQ(below.atLo.extinction, 2.0);
  const auto above = tf.evaluatePiece(1.0, 1.5);
  EXPECT_DOUBLE_EQ(above.atLo.extinction, 10.0);
  const auto reversed = tf.evaluatePiece(1.0, 0.5);  // the ends follow the arguments
  EXPECT_DOUBLE_EQ(reversed.atLo.extinction, 3.0);
  EXPECT_DOUBLE_EQ(reversed.atHi.extinction, 2.0);
  const auto outside = tf.evaluatePiece(-3, -1);
  EXPECT_EQ(outside.atLo.extinction, 1.0);
  EXPECT_EQ(outside.atHi.extinction, 1.0);
}

TEST(TransferFunction, BreakpointsAreTheDistinctEntries) {
  const TransferFunction tf(kTable);
  EXPECT_EQ(tf.breakpoints(), (std::vector<double>{0.0, 1.0, 2.0}));
}

TEST(TransferFunction, SplitsAnIntervalAtEveryInteriorBreakpointInEitherDirection) {
  const TransferFunction tf(kTable);
  std::vector<double> f;
  tf.splitInterval(-1, 3, f);
  EXPECT_EQ(f, (std::vector<double>{0.25, 0.5, 0.75}));
  f.clear();
  tf.splitInterval(3, -1, f);  // descending: fractions still ascend
  EXPECT_EQ(f, (std::vector<double>{0.25, 0.5, 0.75}));
  f.clear();
  tf.splitInterval(0, 1, f);  // breakpoints at the ends are not interior
  EXPECT_TRUE(f.empty());
  tf.splitInterval(1.5, 1.5, f);
  EXPECT_TRUE(f.empty());
}

TEST(TransferFunction, LinearPiecesCoverTheIntervalFromItsStart) {
  const TransferFunction tf(kTable);
  std::vector<double> scratch;
  std::vector<TransferFunction::LinearPiece> p;
  tf.linearPieces(3, -1, scratch, p);  // descending: pieces from s0 = 3 down to s1 = -1
  ASSERT_EQ(p.size(), 4u);
  const double f[5] = {0, 0.25, 0.5, 0.75, 1}, s[5] = {3, 2, 1, 0, -1};
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(p[k].f0, f[k]);
    EXPECT_EQ(p[k].f1, f[k + 1]);
    EXPECT_EQ(p[k].s0, s[k]);
    EXPECT_EQ(p[k].s1, s[k + 1]);
    const TransferFunction::Ends e = tf.evaluatePiece(s[k], s[k + 1]);
    EXPECT_EQ(p[k].ends.atLo.extinction, e.atLo.extinction);
    EXPECT_EQ(p[k].ends.atHi.extinction, e.atHi.extinction);
  }
  tf.linearPieces(1.5, 1.5, scratch, p);  // a constant scalar: one piece, the whole interval
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].f0, 0.0);
  EXPECT_EQ(p[0].f1, 1.0);
}

TEST(TransferFunction, SingleEntryIsConstant) {
  const TransferFunction tf(table({{0.5, {0.2, 0.4, 0.6}, 2.0}}));
  EXPECT_EQ(tf.evaluate(-1).extinction, 2.0);
  EXPECT_EQ(tf.evaluate(4).color, glm::dvec3(0.2, 0.4, 0.6));
  std::vector<double> f;
  tf.splitInterval(0, 1, f);
  EXPECT_EQ(f, std::vector<double>{0.5});
}

TEST(TransferFunction, AffinePieceExtendsTheGoverningPieceBeyondItsEnds) {
  const TransferFunction tf(kTable);
  const TransferFunction::Affine a = tf.affineAt(0.25);  // the ramp from 0 (tau 1) to 1 (tau 3)
  EXPECT_DOUBLE_EQ(a(0.25).extinction, 1.5);
  EXPECT_DOUBLE_EQ(a(-0.5).extinction, 0.0);  // extended, not clamped
  EXPECT_DOUBLE_EQ(a(1.5).extinction, 4.0);
  EXPECT_DOUBLE_EQ(a(0.5).color.g, 0.5);
  EXPECT_EQ(tf.affineAt(1.0)(1.0).extinction, 10.0);  // at the jump: the entry above
  EXPECT_EQ(tf.affineAt(-3)(-10).extinction, 1.0);    // outside the table: constant
  EXPECT_EQ(tf.affineAt(5)(0).extinction, 10.0);
}

// 0 below 1 (a jump to tau 2 at 1), zero colour but tau 1 on [3, 4], zero
// again from 5 on.
const TransferFunctionSpec kClear = table({{1.0, {0, 0, 0}, 0.0},
                                           {1.0, {0, 1, 0}, 2.0},
                                           {3.0, {0, 0, 0}, 1.0},
                                           {4.0, {0, 0, 0}, 1.0},
                                           {5.0, {0, 0, 0}, 0.0}});

TEST(TransferFunction, VanishesWhereExtinctionAndColourAreZeroOnTheWholeRange) {
  const TransferFunction tf(kClear);
  EXPECT_TRUE(tf.vanishesOn(-5, 0.9, true));
  EXPECT_FALSE(tf.vanishesOn(-5, 1.0, true));  // at 1 the entry above governs
  EXPECT_TRUE(tf.vanishesOn(5, 50, true));
  EXPECT_FALSE(tf.vanishesOn(4.5, 5, true));  // tau falls to 0 at 5 only
  EXPECT_FALSE(tf.vanishesOn(3.2, 3.8, false));
  EXPECT_FALSE(tf.vanishesOn(0.5, 7, true));
  const auto intervals = tf.vanishingIntervals(true);
  ASSERT_EQ(intervals.size(), 2u);  // (-inf, 1), open at the jump, and [5, inf)
  EXPECT_EQ(intervals[0].lo, -INFINITY);
  EXPECT_EQ(intervals[0].hi, 1.0);
  EXPECT_TRUE(intervals[0].hiOpen);
  EXPECT_TRUE(intervals[0].holds(-5, 0.9));
  EXPECT_FALSE(intervals[0].holds(-5, 1.0));
  EXPECT_EQ(intervals[1].lo, 5.0);
  EXPECT_FALSE(intervals[1].loOpen);
  EXPECT_EQ(intervals[1].hi, INFINITY);
  // Zero at both sides of 1 when the jump is into a zero entry: one interval.
  const TransferFunction zeroJump(table({{1.0, {0, 0, 0}, 0.0}, {1.0, {0, 0, 0}, 0.0}, {2.0, {0, 0, 0}, 0.0},
                                         {3.0, {1, 1, 1}, 1.0}}));
  const auto merged = zeroJump.vanishingIntervals(true);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].lo, -INFINITY);
  EXPECT_EQ(merged[0].hi, 2.0);
  // Colour need not vanish when it is never emitted (williams_max).
  const TransferFunction glowing(table({{0.0, {1, 1, 1}, 0.0}, {1.0, {1, 1, 1}, 0.0}, {2.0, {1, 1, 1}, 1.0}}));
  EXPECT_TRUE(glowing.vanishingIntervals(true).empty());
  ASSERT_EQ(glowing.vanishingIntervals(false).size(), 1u);
  EXPECT_EQ(glowing.vanishingIntervals(false)[0].hi, 1.0);
}

// The intervals say what vanishesOn says, for every range with ends at the
// breakpoints, between them and beyond them, on tables with jumps into and
// out of zero, isolated zeros and zero colour under non-zero extinction.
TEST(TransferFunction, VanishingIntervalsHoldExactlyTheRangesThatVanish) {
  const std::vector<TransferFunctionSpec> tables = {
      kClear,
      table({{0.0, {0, 0, 0}, 0.0}, {1.0, {0, 0, 0}, 1.0}, {2.0, {0, 0, 0}, 0.0}, {2.0, {1, 0, 0}, 0.0},
             {3.0, {0, 0, 0}, 0.0}, {3.0, {0, 0, 0}, 0.0}, {4.0, {0, 0, 0}, 0.5}}),
      table({{-1.0, {0, 0, 1}, 2.0}, {0.0, {0, 0, 0}, 0.0}, {0.0, {0, 0, 0}, 3.0}, {1.0, {0, 0, 0}, 0.0},
             {1.5, {0, 0, 0}, 0.0}}),
      table({{0.5, {0, 0, 0}, 0.0}})};
  for (const TransferFunctionSpec& spec : tables) {
    const TransferFunction tf(spec);
    std::vector<double> at = {-1e300};
    for (double b : tf.breakpoints()) {
      at.push_back(b - 0.25);
      at.push_back(b - 1e-6);
      at.push_back(b);
      at.push_back(b + 1e-6);
      at.push_back(b + 0.25);
    }
    at.push_back(1e300);
    std::sort(at.begin(), at.end());
    for (bool colorToo : {false, true}) {
      const auto intervals = tf.vanishingIntervals(colorToo);
      for (size_t i = 0; i < at.size(); ++i)
        for (size_t j = i; j < at.size(); ++j) {
          bool held = false;
          for (const auto& v : intervals) held = held || v.holds(at[i], at[j]);
          EXPECT_EQ(held, tf.vanishesOn(at[i], at[j], colorToo))
              << "[" << at[i] << ", " << at[j] << "] colorToo " << colorToo;
        }
    }
  }
}

}  // namespace
}  // namespace vkvr
