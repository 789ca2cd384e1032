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

#include <array>
#include <cstddef>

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
