#include "transfer/transfer_function.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace vkvr {
namespace {
TransferSample sampleOf(const TransferPoint& p) { return {p.color, p.extinction}; }

TransferSample lerp(const TransferPoint& p, const TransferPoint& q, double s) {
  const double f = (s - p.s) / (q.s - p.s);
  return {p.color + f * (q.color - p.color), p.extinction + f * (q.extinction - p.extinction)};
}
}  // namespace

TransferFunction::TransferFunction(const TransferFunctionSpec& spec) : points_(spec.points) {
  // The spec loader guarantees a non-empty, sorted table; a programmer error otherwise.
  assert(!points_.empty());
  assert(std::is_sorted(points_.begin(), points_.end(),
                        [](const TransferPoint& a, const TransferPoint& b) { return a.s < b.s; }));
  for (const auto& p : points_)
    if (breakpoints_.empty() || breakpoints_.back() != p.s) breakpoints_.push_back(p.s);
}

int TransferFunction::pieceAt(double s) const {
  const auto it = std::upper_bound(points_.begin(), points_.end(), s,
                                   [](double v, const TransferPoint& p) { return v < p.s; });
  return static_cast<int>(it - points_.begin()) - 1;
}

TransferSample TransferFunction::evaluate(double s) const {
  const int i = pieceAt(s);
  if (i < 0) return sampleOf(points_.front());
  if (i + 1 >= static_cast<int>(points_.size())) return sampleOf(points_.back());
  // s_i <= s < s_{i+1} with s_i < s_{i+1}: pieceAt returns the last entry at s_i.
  return lerp(points_[i], points_[i + 1], s);
}

TransferFunction::Ends TransferFunction::evaluatePiece(double lo, double hi) const {
  if (lo == hi) {
    const TransferSample v = evaluate(lo);
    return {v, v};
  }
  // The midpoint lies strictly inside the piece, so it picks the right side of
  // a discontinuity at either end; the piece's linear formula is then
  // evaluated (not clamped) at the ends.
  const int i = pieceAt(0.5 * (lo + hi));
  if (i < 0) return {sampleOf(points_.front()), sampleOf(points_.front())};
  if (i + 1 >= static_cast<int>(points_.size())) return {sampleOf(points_.back()), sampleOf(points_.back())};
  return {lerp(points_[i], points_[i + 1], lo), lerp(points_[i], points_[i + 1], hi)};
}

void TransferFunction::splitInterval(double s0, double s1, std::vector<double>& fractions) const {
  if (s0 == s1) return;
  const double lo = std::min(s0, s1), hi = std::max(s0, s1);
  const auto first = std::upper_bound(breakpoints_.begin(), breakpoints_.end(), lo);
  const auto last = std::lower_bound(breakpoints_.begin(), breakpoints_.end(), hi);
  const double inv = 1.0 / (s1 - s0);
  const size_t start = fractions.size();
  for (auto it = first; it < last; ++it) fractions.push_back((*it - s0) * inv);
  if (s1 < s0) std::reverse(fractions.begin() + static_cast<std::ptrdiff_t>(start), fractions.end());
}

void TransferFunction::linearPieces(double s0, double s1, std::vector<double>& fractions,
                                    std::vector<LinearPiece>& pieces) const {
  pieces.clear();
  fractions.clear();
  splitInterval(s0, s1, fractions);
  double fa = 0.0, sa = s0;
  for (size_t k = 0; k <= fractions.size(); ++k) {
    const bool last = k == fractions.size();
    const double fb = last ? 1.0 : fractions[k];
    const double sb = last ? s1 : s0 + fb * (s1 - s0);
    if (fb > fa) pieces.push_back({fa, fb, sa, sb, evaluatePiece(sa, sb)});
    fa = fb;
    sa = sb;
  }
}

TransferFunction::Affine TransferFunction::affineAt(double s) const {
  const int i = pieceAt(s);
  Affine a;
  a.s = s;
  if (i < 0 || i + 1 >= static_cast<int>(points_.size())) {
    a.at = sampleOf(i < 0 ? points_.front() : points_.back());
    return a;  // slope zero
  }
  const TransferPoint &p = points_[size_t(i)], &q = points_[size_t(i) + 1];
  const double inv = 1.0 / (q.s - p.s);  // s_i < s_{i+1}: pieceAt returns the last entry at s_i
  a.at = lerp(p, q, s);
  a.slope = {(q.color - p.color) * inv, (q.extinction - p.extinction) * inv};
  return a;
}

bool TransferFunction::vanishesOn(double lo, double hi, bool colorToo) const {
  auto zero = [&](const TransferSample& v) { return v.extinction == 0.0 && (!colorToo || v.color == glm::dvec3(0.0)); };
  if (!zero(evaluate(lo)) || !zero(evaluate(hi))) return false;
  // Piecewise linear: between lo and hi its extremes are at the entries
  // (both sides of a discontinuity are entries of their own).
  auto it = std::lower_bound(points_.begin(), points_.end(), lo,
                             [](const TransferPoint& p, double v) { return p.s < v; });
  for (; it != points_.end() && it->s <= hi; ++it)
    if (!zero(sampleOf(*it))) return false;
  return true;
}

std::vector<TransferFunction::Interval> TransferFunction::vanishingIntervals(bool colorToo) const {
  // The real line is the breakpoints and the open gaps between them (and
  // the two outer rays). The table is affine on a gap, so it vanishes on the
  // whole gap or on at most one point of it, which is left out (the answer
  // only shrinks: cells there are integrated, to nothing); a breakpoint
  // vanishes on its own (evaluate: the entry above a jump). Runs of
  // vanishing parts, in order, are the intervals: a run that begins or ends
  // with a gap is open there.
  const std::vector<double>& b = breakpoints_;
  auto gapVanishes = [&](size_t k) {  // the gap below b[k] (k == b.size(): above the last)
    const double lo = k == 0 ? b.front() - 2.0 : b[k - 1], hi = k == b.size() ? b.back() + 2.0 : b[k];
    // Affine on the gap: zero at two interior points is zero throughout.
    return vanishesOn(lo + (hi - lo) / 3, lo + (hi - lo) / 3, colorToo) &&
           vanishesOn(hi - (hi - lo) / 3, hi - (hi - lo) / 3, colorToo);
  };
  std::vector<Interval> out;
  bool open = false;  // the last part vanished, so out.back() is being extended
  for (size_t k = 0; k <= b.size(); ++k) {
    const double below = k == 0 ? -INFINITY : b[k - 1], above = k == b.size() ? INFINITY : b[k];
    if (gapVanishes(k)) {
      if (open) out.back().hi = above;
      else out.push_back({below, above, true, true});
      out.back().hiOpen = true;
      open = true;
    } else {
      open = false;
    }
    if (k == b.size()) break;
    if (vanishesOn(b[k], b[k], colorToo)) {
      if (open) out.back().hiOpen = false;
      else out.push_back({b[k], b[k], false, false});
      open = true;
    } else {
      open = false;
    }
  }
  return out;
}

}  // namespace vkvr
