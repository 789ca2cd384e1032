// The transfer function exactly as the paper tabulates it (Williams & Uselton
// 1996, Section 3): entries (s_i, c_i, e_i) with s_i <= s_{i+1}; below s_1
// the first entry, above s_n the last, linear in between; two consecutive
// entries with equal s are a discontinuity. c is kappa (williams_max glow) or
// the glow itself (wilhelms_van_gelder); e is the extinction tau per unit
// world length.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "spec/spec.h"

namespace vkvr {

struct TransferSample {
  glm::dvec3 color{0.0};
  double extinction = 0.0;
};

class TransferFunction {
 public:
  explicit TransferFunction(const TransferFunctionSpec& spec);

  // The table at s. Exactly at a discontinuity the entry after it governs
  // (the function is continuous from above there).
  TransferSample evaluate(double s) const;

  // The linear piece of the table that holds on the open scalar interval
  // between lo and hi (which must not straddle a breakpoint), evaluated at
  // both ends; one-sided at a discontinuity. lo == hi gives evaluate(lo) twice.
  struct Ends {
    TransferSample atLo, atHi;
  };
  Ends evaluatePiece(double lo, double hi) const;

  // Distinct s_i, ascending: where the table's pieces meet.
  const std::vector<double>& breakpoints() const { return breakpoints_; }

  // The scalar interval from s0 to s1 (either order) split at every
  // breakpoint strictly inside it: appends the fractions f in (0, 1),
  // ascending, at which s0 + f (s1 - s0) is a breakpoint.
  void splitInterval(double s0, double s1, std::vector<double>& fractions) const;

  // The interval from s0 to s1 cut at those breakpoints into the pieces on
  // which the table is linear, in order from s0: each piece's fractions of the
  // interval (f0 < f1; 0 and 1 at the ends), its end scalars (s1 itself at
  // the end) and the table's values there. fractions is scratch.
  struct LinearPiece {
    double f0, f1;
    double s0, s1;
    Ends ends;
  };
  void linearPieces(double s0, double s1, std::vector<double>& fractions, std::vector<LinearPiece>& pieces) const;

  // The table piece governing values just above s (one-sided at a
  // discontinuity, constant outside the table) as an affine function of the
  // scalar, extended beyond its piece rather than clamped:
  //     value(x) = at + slope * (x - s).
  // Applied to the Bernstein coefficients of a polynomial scalar (which may
  // lie outside the piece even where the scalar does not) it gives those of
  // extinction and colour.
  struct Affine {
    double s = 0.0;
    TransferSample at, slope;
    TransferSample operator()(double x) const {
      return {at.color + (x - s) * slope.color, at.extinction + (x - s) * slope.extinction};
    }
  };
  Affine affineAt(double s) const;

  // Whether extinction (and, with colorToo, colour) is zero at every scalar
  // in [lo, hi]: a cell whose values lie there adds nothing to a ray.
  bool vanishesOn(double lo, double hi, bool colorToo) const;

  // The set where extinction (and, with colorToo, colour) is zero as maximal
  // intervals, ascending, each end open or closed (an end at a jump out of
  // zero is open; the outer ones may reach -inf or +inf): for lo <= hi,
  // vanishesOn(lo, hi) iff one interval holds [lo, hi].
  struct Interval {
    double lo, hi;
    bool loOpen = false, hiOpen = false;
    bool holds(double a, double b) const { return (loOpen ? lo < a : lo <= a) && (hiOpen ? b < hi : b <= hi); }
  };
  std::vector<Interval> vanishingIntervals(bool colorToo) const;

 private:
  // The table piece governing values just above s (index of the last entry
  // with s_i <= s; -1 below the table).
  int pieceAt(double s) const;

  std::vector<TransferPoint> points_;
  std::vector<double> breakpoints_;
};

}  // namespace vkvr
