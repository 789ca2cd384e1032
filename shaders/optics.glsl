// The GLSL twin of renderer/optics/optics.h (the segment integral of the
// optical model, Williams & Max 1992, in the Psi form of Moreland & Angel
// 2004), in float. tests/vk/optics_glsl_test.cpp proves it agrees with the
// C++ integratePiece on a grid of segment parameters.
//
// A piece of ray of length L runs from its back end (away from the eye) to its
// front end; tau and colour are linear in distance along it. The result is
// vec4(emitted rgb, transmittance): light I entering the back leaves the front
// as emitted + transmittance * I.

const int kAbsorptionEmission = 0;
const int kEmissionOnly = 1;
const int kAbsorptionOnly = 2;
const int kGlowWilliamsMax = 0;      // g = kappa * tau
const int kGlowWilhelmsVanGelder = 1;  // g = c

// exp(x^2) erfc(x) for x >= 0: the Numerical Recipes Chebyshev fit of erfc
// with its exp(-x^2) factor left out (fractional error < 1.2e-7), so large x
// neither underflows nor loses the ratio.
float erfcxPos(float x) {
  float t = 1.0 / (1.0 + 0.5 * x);
  return t * exp(-1.26551223 + t * (1.00002368 + t * (0.37409196 + t * (0.09678418 +
         t * (-0.18628806 + t * (0.27886807 + t * (-1.13520398 + t * (1.48851587 +
         t * (-0.82215223 + t * 0.17087277)))))))));
}

// Dawson's integral F(x) = exp(-x^2) int_0^x exp(t^2) dt, Rybicki's method
// (h = 0.4, six terms) with a Taylor series below 0.2 (error ~2e-7).
float dawson(float x) {
  const float H = 0.4;
  float ax = abs(x);
  if (ax < 0.2) {
    float x2 = x * x;
    return x * (1.0 - (2.0 / 3.0) * x2 * (1.0 - 0.4 * x2 * (1.0 - (2.0 / 7.0) * x2)));
  }
  float n0 = 2.0 * round(0.5 * ax / H);
  float xp = ax - n0 * H;
  float e1 = exp(2.0 * xp * H);
  float e2 = e1 * e1;
  float d1 = n0 + 1.0, d2 = d1 - 2.0, sum = 0.0;
  // exp(-((2i + 1) h)^2), i = 0..5
  const float c[6] = float[](0.852143789, 0.236927759, 0.0183156389, 0.000393669041, 2.3525752e-06, 3.90893843e-09);
  for (int i = 0; i < 6; ++i) {
    sum += c[i] * (e1 / d1 + 1.0 / (d2 * e1));
    d1 += 2.0;
    d2 -= 2.0;
    e1 *= e2;
  }
  return 0.5641895835 * sign(x) * exp(-xp * xp) * sum;
}

// int_0^1 exp(-m u) du = (1 - e^-m)/m, by its series where 1 - e^-m cancels.
float psiHomogeneous(float m) {
  if (m < 0.1) return 1.0 - m * (0.5 - m * (1.0 / 6.0 - m * (1.0 / 24.0 - m / 120.0)));
  return (1.0 - exp(-m)) / m;
}

// K1(m) = int_0^1 u(1-u) e^{-mu} du and K2(m) = int_0^1 u^2(1-u)^2 e^{-mu} du:
// the first two terms of Psi's expansion in d when tau is nearly constant.
float psiK1(float m) {
  if (m < 2.0) {
    float term = 1.0, sum = 0.0;
    for (int n = 0; n < 24; ++n) {
      sum += term / (float(n + 2) * float(n + 3));
      term *= -m / float(n + 1);
    }
    return sum;
  }
  float e = exp(-m);
  return (1.0 - e * (1.0 + m)) / (m * m) - (2.0 - e * (m * m + 2.0 * m + 2.0)) / (m * m * m);
}
float psiK2(float m) {
  if (m < 8.0) {
    float term = 1.0, sum = 0.0;
    for (int n = 0; n < 40; ++n) {
      sum += 2.0 * term / (float(n + 3) * float(n + 4) * float(n + 5));
      term *= -m / float(n + 1);
    }
    return sum;
  }
  float r = 1.0 / m;  // asymptotic; the e^-m terms are below 3.4e-4 relative
  return r * r * r * (2.0 - r * (12.0 - 24.0 * r));
}

// Gauss-Legendre rules on [0, 1], 5 points then 8 points. For optical depths
// up to 1 the integrand exp(-O) (times linear colour and tau) is entire and
// tame, so 5 points are exact to float precision (absolute error of a piece,
// worst of 3000 random ones with colour in [0, 1]: 5.4e-9) and, unlike the
// closed forms, nothing cancels (as in optics.cpp's small-depth regime); 8
// points serve g = c up to depth 8. Fixed rules, unrolled: on lavapipe a loop
// of varying length over a table of rules cost more than the 8 points.
const float kGaussX[13] = float[](
    0.0469100770, 0.2307653449, 0.5000000000, 0.7692346551, 0.9530899230,
    0.0198550718, 0.1016667613, 0.2372337950, 0.4082826788, 0.5917173212, 0.7627662050, 0.8983332387, 0.9801449282);
const float kGaussW[13] = float[](
    0.1184634425, 0.2393143352, 0.2844444444, 0.2393143352, 0.1184634425,
    0.0506142681, 0.1111905172, 0.1568533229, 0.1813418917, 0.1813418917, 0.1568533229, 0.1111905172, 0.0506142681);
const int kGauss5 = 0, kGauss8 = 5;
const float kSmallDepth = 1.0;
const float kGaussDepthWvg = 8.0;

// Optical depth from the front to x in [0, 1] (front = 0), a = tauBack*L, b = tauFront*L.
float depthFromFront(float a, float b, float x) { return b * x + 0.5 * (a - b) * x * x; }

// Psi = int_0^1 exp(-b u + d u^2) du with a = tauBack*L, b = tauFront*L,
// d = (b - a)/2 (u measured from the front): erfcx form when tau grows toward
// the back, Dawson form when it shrinks, a series in d when nearly constant.
float psi(float a, float b) {
  if (max(a, b) <= kSmallDepth) {
    float sum = 0.0;
    for (int i = kGauss5; i < kGauss5 + 5; ++i) sum += kGaussW[i] * exp(-depthFromFront(a, b, kGaussX[i]));
    return sum;
  }
  float d = 0.5 * (b - a);
  float m = 0.5 * (a + b);
  if (abs(d) <= 0.01) return psiHomogeneous(m) - d * psiK1(m) + 0.5 * d * d * psiK2(m);
  float T = exp(-m);
  if (d < 0.0) {
    float s = sqrt(-d);
    float y0 = b / (2.0 * s);
    return 0.88622692545 * (erfcxPos(y0) - T * erfcxPos(y0 + s)) / s;
  }
  float s = sqrt(d);
  return (dawson(b / (2.0 * s)) - T * dawson(a / (2.0 * s))) / s;
}

// The power moments M0 = int_0^1 e^{-O}, M1 = int_0^1 x e^{-O} (x from the
// front) for optical depths A = tauFront*L, B = tauBack*L of a thick piece,
// in optics.cpp's two thick regimes. Near-equal ends, |B - A| <= 0.125 max:
// e^{-(B-A) x^2/2} expanded about the homogeneous front, M_n = sum_j h^j/j!
// E_{n+2j}(A) with h = (A - B)/2 and E_k(A) = int_0^1 x^k e^{-Ax} (upward
// recurrence where it is stable, A >= K; else the positive series for E_K and
// the downward recurrence); |h| <= A/14 there, so 17 terms reach float
// precision (tests/vk/optics_glsl_test.cpp). Otherwise M0 = Psi (closed form)
// and M1 from A M0 + (B - A) M1 = 1 - T.
vec2 powerMoments(float A, float B, float T) {
  float c = B - A;
  if (abs(c) > 0.125 * max(A, B)) {
    float m0 = psi(B, A);
    return vec2(m0, (1.0 - T - A * m0) / c);
  }
  const int J = 16;
  const int K = 2 * J + 1;
  float e[K + 1];
  float ea = exp(-A);
  if (A >= float(K)) {
    e[0] = (1.0 - ea) / A;
    for (int k = 1; k <= K; ++k) e[k] = (float(k) * e[k - 1] - ea) / A;
  } else {
    float term = 1.0 / float(K + 1), sum = term;
    for (int i = 1; i < 256 && term > 1e-9 * sum; ++i) {
      term *= A / float(K + 1 + i);
      sum += term;
    }
    e[K] = ea * sum;
    for (int k = K; k >= 1; --k) e[k - 1] = (A * e[k] + ea) / float(k);
  }
  float h = -0.5 * c, coef = 1.0;
  vec2 m = vec2(0.0);
  for (int j = 0; j <= J; ++j) {
    vec2 term = coef * vec2(e[2 * j], e[2 * j + 1]);
    m += term;
    if (abs(term.x) < 1e-9 * m.x && abs(term.y) < 1e-9 * m.y) break;
    coef *= h / float(j + 1);
  }
  return m;
}

// The emission integral over a piece of length L by the Gauss rule of `count`
// nodes from `first`, with optical depths a = tauBack*L, b = tauFront*L.
vec3 gaussEmission(int first, int count, float L, float tauFront, float tauBack, vec3 cFront, vec3 cBack, int glow) {
  float a = tauBack * L, b = tauFront * L;
  vec3 e = vec3(0.0);
  for (int i = first; i < first + count; ++i) {
    float x = kGaussX[i];
    vec3 g = glow == kGlowWilliamsMax ? mix(cFront, cBack, x) * mix(tauFront, tauBack, x) : mix(cFront, cBack, x);
    e += kGaussW[i] * g * exp(-depthFromFront(a, b, x));
  }
  return L * e;
}

// 1 - e^{-y} for 0 <= y <= kSmallDepth, with no cancellation: y times a
// degree-6 fit of (1 - e^{-y})/y on [0, 1] (the Chebyshev fit; relative
// error 1.7e-7 in float).
float oneMinusExp(float y) {
  return y * (1.0 + y * (-0.49999973 + y * (0.16666296 + y * (-0.041645728 + y * (0.0082743298 +
         y * (-0.0013003913 + y * 0.00012912790))))));
}

// absorption_emission, max(tau) * L <= kSmallDepth, where 1 - Psi computed as
// such would cancel. Williams-Max glow: Moreland & Angel's c_f (1 - Psi) +
// c_b (Psi - T) with 1 - Psi = int_0^1 (1 - e^{-O}) by the 5-point rule and
// Psi - T = (1 - T) - (1 - Psi), about half of 1 - T: one scalar sum where
// the emission itself would take a colour per node. Wilhelms-Van Gelder: the
// emission by the rule.
vec4 thinPiece(float L, float tauFront, float tauBack, vec3 cFront, vec3 cBack, int glow) {
  float a = tauBack * L, b = tauFront * L;
  float absorbed = oneMinusExp(0.5 * (a + b));  // 1 - T
  if (glow == kGlowWilliamsMax) {
    float oneMinusPsi = 0.0;
    for (int i = kGauss5; i < kGauss5 + 5; ++i) oneMinusPsi += kGaussW[i] * oneMinusExp(depthFromFront(a, b, kGaussX[i]));
    return vec4(cFront * oneMinusPsi + cBack * (absorbed - oneMinusPsi), 1.0 - absorbed);
  }
  return vec4(gaussEmission(kGauss5, 5, L, tauFront, tauBack, cFront, cBack, glow), 1.0 - absorbed);
}

vec4 integratePiece(float L, float tauFront, float tauBack, vec3 cFront, vec3 cBack, int model, int glow) {
  if (model == kAbsorptionOnly) return vec4(0.0, 0.0, 0.0, exp(-0.5 * L * (tauFront + tauBack)));
  if (model == kEmissionOnly) {
    vec3 e = glow == kGlowWilliamsMax
                 ? L * ((cBack * tauBack + cFront * tauFront) / 3.0 + (cBack * tauFront + cFront * tauBack) / 6.0)
                 : L * 0.5 * (cFront + cBack);
    return vec4(e, 1.0);
  }
  float a = tauBack * L, b = tauFront * L;
  if (max(a, b) <= kSmallDepth) return thinPiece(L, tauFront, tauBack, cFront, cBack, glow);
  float T = exp(-0.5 * (a + b));
  // For g = c the 8-point rule also serves up to depth 8 (error 1.7e-23 * 8^16
  // ~ 5e-9, optics.cpp's bound), where powerMoments' recurrence would lose
  // max(A,B)/|B-A| in float.
  if (glow == kGlowWilhelmsVanGelder && max(a, b) <= kGaussDepthWvg)
    return vec4(gaussEmission(kGauss8, 8, L, tauFront, tauBack, cFront, cBack, glow), T);
  if (glow == kGlowWilhelmsVanGelder) {
    // g = c linear: L (c_f (M0 - M1) + c_b M1), two non-negative terms (e^{-O}
    // falls with x, so M1 <= M0 / 2).
    vec2 m = powerMoments(b, a, T);
    return vec4(L * (cFront * (m.x - m.y) + cBack * m.y), T);
  }
  // Williams-Max glow: the emission kappa*tau integrates to
  // c_f (1 - Psi) + c_b (Psi - T) (Moreland & Angel 2004).
  float P = psi(a, b);
  return vec4(cFront * (1.0 - P) + cBack * (P - T), T);
}

// A homogeneous piece (tau and colour constant over its length L): the
// closed form of integratePiece with equal ends, for the ray marcher's fixed
// steps. 1 - T from oneMinusExp where the depth is small (nothing cancels).
vec4 homogeneousPiece(float L, float tau, vec3 c, int model, int glow) {
  float y = tau * L;
  if (model == kEmissionOnly) return vec4(glow == kGlowWilliamsMax ? c * y : c * L, 1.0);
  float absorbed = y <= kSmallDepth ? oneMinusExp(y) : 1.0 - exp(-y);  // 1 - T
  if (model == kAbsorptionOnly) return vec4(0.0, 0.0, 0.0, 1.0 - absorbed);
  // Williams-Max: int_0^L kappa tau e^{-tau x} dx = kappa (1 - T); g = c:
  // c L (1 - T) / y, with (1 - T) / y -> 1 as y -> 0.
  vec3 e = glow == kGlowWilliamsMax ? c * absorbed : c * (L * (y > 0.0 ? absorbed / y : 1.0));
  return vec4(e, 1.0 - absorbed);
}
