// Bernstein-form polynomials against the power basis: each operation checked
// on random polynomials by evaluating both sides at many points.
#include "optics/bernstein.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/glm.hpp>

namespace vkvr {
namespace {

using bernstein::Poly;

// p(x) = sum_k b_k C(n,k) x^k (1-x)^(n-k), written out.
template <size_t N>
double direct(const Poly<double, N>& b, double x) {
  double sum = 0;
  for (size_t k = 0; k < N; ++k) sum += b[k] * bernstein::binomial(N - 1, k) * std::pow(x, k) * std::pow(1 - x, N - 1 - k);
  return sum;
}

template <size_t N>
Poly<double, N> randomPoly(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Poly<double, N> b;
  for (double& v : b) v = u(rng);
  return b;
}

TEST(Bernstein, EvaluateIsTheDefinitionAndExactAtTheEnds) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const auto b = randomPoly<5>(rng);
    EXPECT_EQ(bernstein::evaluate(b, 0.0), b[0]);
    EXPECT_EQ(bernstein::evaluate(b, 1.0), b[4]);
    for (double x = 0; x <= 1; x += 0.0625) EXPECT_NEAR(bernstein::evaluate(b, x), direct(b, x), 1e-14);
  }
}

TEST(Bernstein, RestrictGivesTheSamePolynomialOnTheSubinterval) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const auto b = randomPoly<4>(rng);
    const double x0 = u(rng), x1 = u(rng);  // either order
    const auto r = bernstein::restrict(b, x0, x1);
    for (double y = 0; y <= 1; y += 0.125) EXPECT_NEAR(direct(r, y), direct(b, x0 + y * (x1 - x0)), 1e-14);
  }
  const auto b = randomPoly<4>(rng);
  EXPECT_EQ(bernstein::restrict(b, 0.0, 1.0), b);  // bitwise
}

TEST(Bernstein, ElevateMultiplyAndIntegrateAgreeWithThePowerBasis) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const auto a = randomPoly<4>(rng);
    const auto b = randomPoly<3>(rng);
    const auto up = bernstein::elevate<7>(a);
    const auto product = bernstein::multiply(a, b);
    static_assert(std::tuple_size_v<decltype(product)> == 6);
    const auto primitive = bernstein::integral(a);
    for (double x = 0; x <= 1; x += 0.0625) {
      EXPECT_NEAR(direct(up, x), direct(a, x), 1e-14);
      EXPECT_NEAR(direct(product, x), direct(a, x) * direct(b, x), 1e-14);
      // int_0^x p by Simpson's rule on 64 panels (exact for cubics).
      double simpson = 0;
      const double h = x / 64;
      for (int i = 0; i < 64; ++i)
        simpson += h / 6 * (direct(a, i * h) + 4 * direct(a, (i + 0.5) * h) + direct(a, (i + 1) * h));
      EXPECT_NEAR(direct(primitive, x), simpson, 1e-14);
    }
  }
}

TEST(Bernstein, WorksPerColourChannel) {
  const Poly<glm::dvec3, 2> line{glm::dvec3(0, 1, 2), glm::dvec3(1, 1, 0)};
  const auto cubic = bernstein::elevate<4>(line);
  EXPECT_EQ(bernstein::evaluate(cubic, 0.5), glm::dvec3(0.5, 1, 1));
  EXPECT_EQ(cubic[0], line[0]);
  EXPECT_EQ(cubic[3], line[1]);
}

}  // namespace
}  // namespace vkvr
