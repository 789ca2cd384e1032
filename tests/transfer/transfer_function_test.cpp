// The paper's table semantics (Williams & Uselton 1996, Section 3), checked on
// hand-computed values.
#include "transfer/transfer_function.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace vkvr
