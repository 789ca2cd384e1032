#include "transfer/transfer_function.h"

#include <algorithm>
#include <cassert>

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

}  // namespace vkvr
