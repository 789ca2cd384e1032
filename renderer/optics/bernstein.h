// Polynomials on [0, 1] in the Bernstein basis, the form every polynomial
// along a ray piece takes here (the cubic scalar of a trilinear cell, its
// extinction and colour, the glow, the optical depth):
//     p(x) = sum_k b_k C(n, k) x^k (1 - x)^(n - k),   n = N - 1.
// Why Bernstein: p(0) = b_0 and p(1) = b_n exactly, every value lies in
// [min b_k, max b_k] (a cheap range bound for skipping and for root
// isolation), and restricting p to a sub-interval, raising its degree,
// multiplying two of them and integrating are short, cancellation-free
// recurrences. T is double or glm::dvec3 (one polynomial per colour channel).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace vkvr::bernstein {

template <class T, size_t N>
using Poly = std::array<T, N>;  // degree N - 1

// p(x) by de Casteljau's algorithm (stable for x in [0, 1]; exact at 0 and 1).
template <class T, size_t N>
T evaluate(const Poly<T, N>& b, double x) {
  Poly<T, N> w = b;
  for (size_t r = 1; r < N; ++r)
    for (size_t i = 0; i + r < N; ++i) w[i] = (1 - x) * w[i] + x * w[i + 1];
  return w[0];
}

// The blossom of p at (x0 repeated N-1-k times, x1 repeated k times): the
// k-th coefficient of p restricted to [x0, x1].
template <class T, size_t N>
T blossom(const Poly<T, N>& b, double x0, double x1, size_t k) {
  Poly<T, N> w = b;
  for (size_t r = 1; r < N; ++r) {
    const double x = r <= k ? x1 : x0;
    for (size_t i = 0; i + r < N; ++i) w[i] = (1 - x) * w[i] + x * w[i + 1];
  }
  return w[0];
}

// p on [x0, x1], reparametrised to [0, 1] (x0 > x1 reverses it). With
// x0 = 0 and x1 = 1 the coefficients come back bitwise unchanged.
template <class T, size_t N>
Poly<T, N> restrict(const Poly<T, N>& b, double x0, double x1) {
  Poly<T, N> r;
  for (size_t k = 0; k < N; ++k) r[k] = blossom(b, x0, x1, k);
  return r;
}

// The same polynomial written with degree M - 1 >= N - 1.
template <size_t M, class T, size_t N>
Poly<T, M> elevate(const Poly<T, N>& b) {
  static_assert(M >= N);
  Poly<T, M> out;
  out.fill(T(0.0));
  for (size_t k = 0; k < N; ++k) out[k] = b[k];
  for (size_t n = N; n < M; ++n) {  // one degree at a time: degree n - 1 -> n
    Poly<T, M> next = out;
    next[0] = out[0];
    next[n] = out[n - 1];
    for (size_t k = 1; k < n; ++k) {
      const double a = double(k) / double(n);
      next[k] = a * out[k - 1] + (1 - a) * out[k];
    }
    out = next;
  }
  return out;
}

inline constexpr double binomial(size_t n, size_t k) {
  double r = 1;
  for (size_t i = 1; i <= k; ++i) r = r * double(n - k + i) / double(i);
  return r;
}

// The weights of multiply, C(n,i) C(m,j) / C(n+m, i+j), computed at compile time.
template <size_t N, size_t M>
inline constexpr auto kProductWeights = [] {
  std::array<std::array<double, M>, N> w{};
  for (size_t i = 0; i < N; ++i)
    for (size_t j = 0; j < M; ++j) w[i][j] = binomial(N - 1, i) * binomial(M - 1, j) / binomial(N + M - 2, i + j);
  return w;
}();

// p q: c_m = sum_{i+j=m} C(n,i) C(m',j) / C(n+m', m) a_i b_j (all weights
// positive, so the product of non-negative coefficients stays non-negative).
template <class A, class B, size_t N, size_t M>
auto multiply(const Poly<A, N>& a, const Poly<B, M>& b) {
  using T = decltype(a[0] * b[0]);
  Poly<T, N + M - 1> out;
  out.fill(T(0.0));
  for (size_t i = 0; i < N; ++i)
    for (size_t j = 0; j < M; ++j) out[i + j] += kProductWeights<N, M>[i][j] * (a[i] * b[j]);
  return out;
}

// The antiderivative P(x) = int_0^x p, degree one higher: P_0 = 0,
// P_{k+1} = P_k + b_k / N.
template <class T, size_t N>
Poly<T, N + 1> integral(const Poly<T, N>& b) {
  Poly<T, N + 1> out;
  out[0] = T(0.0);
  for (size_t k = 0; k < N; ++k) out[k + 1] = out[k] + b[k] / double(N);
  return out;
}

}  // namespace vkvr::bernstein

namespace vkvr::bernstein {

// p and p' at x by de Casteljau (the last two intermediate values give p').
template <size_t N>
void evaluateWithSlope(const Poly<double, N>& b, double x, double& value, double& slope) {
  static_assert(N >= 2);
  Poly<double, N> w = b;
  for (size_t r = 1; r + 1 < N; ++r)
    for (size_t i = 0; i + r < N; ++i) w[i] = (1 - x) * w[i] + x * w[i + 1];
  value = (1 - x) * w[0] + x * w[1];
  slope = double(N - 1) * (w[1] - w[0]);
}

// The derivative, degree one lower: d_k = n (b_{k+1} - b_k).
template <size_t N>
Poly<double, N - 1> derivative(const Poly<double, N>& b) {
  Poly<double, N - 1> d;
  for (size_t k = 0; k + 1 < N; ++k) d[k] = double(N - 1) * (b[k + 1] - b[k]);
  return d;
}

// Sum_i a_i . b_i of two vector polynomials, the products in Bernstein form
// (as multiply): e.g. the gradient along a ray dotted with a direction.
template <size_t N, size_t M>
Poly<double, N + M - 1> dot(const Poly<glm::dvec3, N>& a, const Poly<glm::dvec3, M>& b) {
  constexpr size_t n = N - 1, m = M - 1;
  Poly<double, N + M - 1> out;
  out.fill(0.0);
  for (size_t i = 0; i <= n; ++i)
    for (size_t j = 0; j <= m; ++j)
      out[i + j] += (binomial(n, i) * binomial(m, j) / binomial(n + m, i + j)) * glm::dot(a[i], b[j]);
  return out;
}

// Where p is monotone: the ends 0 < x_1 < ... < 1 of the intervals between
// the interior roots of p' (the critical points), and p there.
template <size_t N>
struct MonotonePieces {
  double x[N + 1] = {};
  double value[N + 1] = {};
  int intervals = 0;
};

// The interior roots of p' solved in closed form up to a quadratic (without
// cancellation: q = -(B + sign(B) sqrt(disc)) / 2, roots q / A and C / q),
// beyond that by isolating the roots of p' itself.
template <size_t N>
int criticalPoints(const Poly<double, N>& b, double* out);

template <size_t N>
MonotonePieces<N> monotonePieces(const Poly<double, N>& b) {
  MonotonePieces<N> m;
  double crit[N + 1];
  const int nc = criticalPoints(b, crit);
  m.x[0] = 0.0;
  m.value[0] = b[0];
  for (int i = 0; i < nc; ++i) {
    m.x[i + 1] = crit[i];
    m.value[i + 1] = evaluate(b, crit[i]);
  }
  m.x[nc + 1] = 1.0;
  m.value[nc + 1] = b[N - 1];
  m.intervals = nc + 1;
  return m;
}

// The root of p(x) = c in (lo, hi), where p - c changes sign and p is
// monotone: Newton's method, falling back to bisection whenever a step
// leaves the bracket, until the bracket is a few ulps wide.
template <size_t N>
double bracketedRoot(const Poly<double, N>& b, double c, double lo, double hi, double pLo) {
  const bool risingAtLo = pLo < c;  // p - c < 0 at lo
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    double v, dv;
    evaluateWithSlope(b, x, v, dv);
    v -= c;
    if (v == 0) return x;
    if ((v < 0) == risingAtLo) lo = x;
    else hi = x;
    if (hi - lo <= 4e-16 * std::max(1.0, std::fabs(x))) break;
    const double next = dv != 0 ? x - v / dv : lo;
    x = (next > lo && next < hi) ? next : 0.5 * (lo + hi);
  }
  return x;
}

// The roots of p(x) = c in (0, 1) (not at the ends), appended ascending:
// one in every monotone interval whose end values c lies strictly between,
// and every interior critical point where p = c exactly (a tangency or a
// double root).
template <size_t N>
void levelRoots(const Poly<double, N>& b, const MonotonePieces<N>& m, double c, std::vector<double>& out) {
  for (int i = 0; i < m.intervals; ++i) {
    const double sa = m.value[i], sb = m.value[i + 1];
    if ((sa < c && c < sb) || (sb < c && c < sa)) out.push_back(bracketedRoot(b, c, m.x[i], m.x[i + 1], sa));
    else if (c == sb && i + 1 < m.intervals) out.push_back(m.x[i + 1]);
  }
}

template <size_t N>
void levelRoots(const Poly<double, N>& b, double c, std::vector<double>& out) {
  double lo = b[0], hi = b[0];
  for (double v : b) lo = std::min(lo, v), hi = std::max(hi, v);
  // A Bernstein polynomial takes its coefficients' extremes inside only if constant.
  if (!(lo < c && c < hi)) return;
  levelRoots(b, monotonePieces(b), c, out);
}

template <size_t N>
int criticalPoints(const Poly<double, N>& b, double* out) {
  if constexpr (N <= 2) {
    return 0;
  } else if constexpr (N == 3) {
    const double d0 = b[1] - b[0], d1 = b[2] - b[1];
    if (d0 == d1) return 0;
    const double x = d0 / (d0 - d1);
    if (!(x > 0 && x < 1)) return 0;
    out[0] = x;
    return 1;
  } else if constexpr (N == 4) {
    // p' = 3 (d0 (1-x)^2 + 2 d1 x (1-x) + d2 x^2) = A x^2 + B x + C (times 3).
    const double d0 = b[1] - b[0], d1 = b[2] - b[1], d2 = b[3] - b[2];
    const double A = d0 - 2 * d1 + d2, B = 2 * (d1 - d0), C = d0;
    double r[2];
    int n = 0;
    if (A == 0) {
      if (B != 0) r[n++] = -C / B;
    } else {
      const double disc = B * B - 4 * A * C;
      if (disc >= 0) {
        const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
        r[n++] = q / A;
        if (q != 0) r[n++] = C / q;
      }
    }
    int m = 0;
    for (int i = 0; i < n; ++i)
      if (r[i] > 0 && r[i] < 1) out[m++] = r[i];
    if (m == 2) {
      if (out[0] > out[1]) std::swap(out[0], out[1]);
      if (out[0] == out[1]) m = 1;
    }
    return m;
  } else {
    const Poly<double, N - 1> d = derivative(b);
    std::vector<double> roots;
    const MonotonePieces<N - 1> pieces = monotonePieces(d);
    levelRoots(d, pieces, 0.0, roots);
    int m = 0;
    for (double x : roots)
      if (m == 0 || x != out[m - 1]) out[m++] = x;
    return m;
  }
}

}  // namespace vkvr::bernstein
