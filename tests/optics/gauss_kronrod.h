// Adaptive Gauss-Kronrod (7/15) quadrature in long double: the independent
// reference the optics tests measure the integrals against.
#pragma once

#include <cmath>

namespace vkvr::testing_reference {

using Ld = long double;

// QUADPACK's 15-point Kronrod nodes / weights and the embedded 7-point Gauss weights.
constexpr Ld kXgk[8] = {0.991455371120812639206854697526329L, 0.949107912342758524526189684047851L,
                        0.864864423359769072789712788640926L, 0.741531185599394439863864773280788L,
                        0.586087235467691130294144845693013L, 0.405845151377397166906606412076961L,
                        0.207784955007898467600689403773245L, 0.0L};
constexpr Ld kWgk[8] = {0.022935322010529224963732008058970L, 0.063092092629978553290700663189204L,
                        0.104790010322250183839876322541518L, 0.140653259715525918745189590510238L,
                        0.169004726639267902826583426598550L, 0.190350578064785409913256402421014L,
                        0.204432940075298892414161999234649L, 0.209482141084727828012999174891714L};
constexpr Ld kWg[4] = {0.129484966168869693270611432679082L, 0.279705391489276667901467771423780L,
                       0.381830050505118944950369775488975L, 0.417959183673469387755102040816327L};

struct Estimate {
  Ld value, error;
};

template <class F>
Estimate gk15(const F& f, Ld lo, Ld hi) {
  const Ld c = (lo + hi) / 2, h = (hi - lo) / 2;
  const Ld fc = f(c);
  Ld k = fc * kWgk[7], g = fc * kWg[3];
  for (int i = 0; i < 7; ++i) {
    const Ld s = f(c - h * kXgk[i]) + f(c + h * kXgk[i]);
    k += kWgk[i] * s;
    if (i % 2 == 1) g += kWg[i / 2] * s;
  }
  return {k * h, std::fabs((k - g) * h)};
}

// Recursive bisection until each interval's Kronrod-Gauss difference (a
// very pessimistic error estimate for the 15-point rule) is below its share of
// the tolerance relative to the whole integral.
template <class F>
Ld integrateOn(const F& f, Ld a, Ld b, Ld budgetPerLength, int depth) {
  const Estimate e = gk15(f, a, b);
  if (depth > 60 || e.error <= budgetPerLength * (b - a)) return e.value;
  const Ld m = (a + b) / 2;
  return integrateOn(f, a, m, budgetPerLength, depth + 1) + integrateOn(f, m, b, budgetPerLength, depth + 1);
}

// The scale the tolerance is relative to comes from 64 panels, not one rule
// over the whole interval: an integrand concentrated between the nodes of a
// single rule (e^{-O} falling by e^{-100} within a few per cent of the
// piece) would otherwise get a scale far too small and a budget below the
// rounding of the sums.
template <class F>
Ld integrate(const F& f, Ld lo, Ld hi, Ld relTol = 1e-13L) {
  Ld scale = 0;
  for (int i = 0; i < 64; ++i) scale += gk15(f, lo + (hi - lo) * i / 64, lo + (hi - lo) * (i + 1) / 64).value;
  return integrateOn(f, lo, hi, relTol * std::fabs(scale) / (hi - lo), 0);
}

}  // namespace vkvr::testing_reference
