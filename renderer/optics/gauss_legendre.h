// Gauss-Legendre nodes and weights on [0, 1], by Newton's method on P_n in
// long double (computed once rather than typed in, so no digit can be wrong).
// The n-point rule integrates polynomials of degree up to 2n - 1 exactly.
#pragma once

#include <array>
#include <cmath>

namespace vkvr {

template <int N>
struct GaussLegendre {
  static constexpr int n = N;
  std::array<double, n> x{}, w{};
  GaussLegendre() {
    for (int i = 0; i < n; ++i) {
      long double z = std::cos(3.14159265358979323846264L * (i + 0.75L) / (n + 0.5L)), dp = 0;
      for (int it = 0; it < 100; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const long double dz = p1 / dp;
        z -= dz;
        if (std::fabs(dz) < 1e-19L) break;
      }
      x[i] = static_cast<double>((1 - z) / 2);
      w[i] = static_cast<double>(1 / ((1 - z * z) * dp * dp));  // 2/((1-z^2)P'^2), halved for [0,1]
    }
  }
};

}  // namespace vkvr
