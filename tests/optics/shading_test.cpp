// The illumination model (optics/shading.h) against values worked out by
// hand from specs/README.md's formulas: a normal facing the light and the
// eye, oblique lights (phong cos^p(theta), blinn_phong cos^p(theta / 2)),
// the two-sided turn, a light behind the surface, point lights, the
// headlight, the gradient floor; and shadingBreaks against the definition
// (each break a root, every sign change on fine sampling found).
#include "optics/shading.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace vkvr {
namespace {

LightingSpec lighting(const std::string& model, std::vector<LightingSpec::Light> lights) {
  LightingSpec l;
  l.model = model;
  l.lights = std::move(lights);
  l.material = {0.25, 0.5, 2.0, 8.0};
  l.ambient = {0.2, 0.4, 0.8};
  return l;
}

LightingSpec::Light directional(glm::dvec3 direction, glm::dvec3 color = glm::dvec3(1.0)) {
  return {"directional", direction, color};
}

const glm::dvec3 kZ{0, 0, 1};

TEST(Shading, FacingTheLightAndTheEye) {
  for (const char* model : {"lambert", "phong", "blinn_phong"}) {
    SCOPED_TRACE(model);
    const Illumination il = illuminationOf(lighting(model, {directional({0, 0, -1}, {1, 0.5, 0.25})}), kZ);
    const LightFactors f = lightFactors(il, kZ, glm::dvec3(0.0), kZ);
    // D = k_a A + k_d C (n.L = 1); S = k_s C (R.V = n.H = 1), none for lambert.
    const glm::dvec3 d = 0.25 * glm::dvec3(0.2, 0.4, 0.8) + 0.5 * glm::dvec3(1, 0.5, 0.25);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(f.diffuse[c], d[c]);
    const glm::dvec3 s = std::string(model) == "lambert" ? glm::dvec3(0.0) : 2.0 * glm::dvec3(1, 0.5, 0.25);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f.specular[c], s[c], 1e-15);
  }
}

TEST(Shading, ObliqueLightPhongAndBlinnPhong) {
  for (double theta : {0.1, 0.5, 1.0, 1.4}) {
    // The light travels toward -L, L = (sin, 0, cos): at theta from the normal.
    const glm::dvec3 L(std::sin(theta), 0, std::cos(theta));
    const Illumination phong = illuminationOf(lighting("phong", {directional(-L)}), kZ);
    const Illumination blinn = illuminationOf(lighting("blinn_phong", {directional(-L)}), kZ);
    const LightFactors p = lightFactors(phong, kZ, glm::dvec3(0.0), kZ), b = lightFactors(blinn, kZ, glm::dvec3(0.0), kZ);
    EXPECT_NEAR(p.diffuse.x, 0.25 * 0.2 + 0.5 * std::cos(theta), 1e-15);
    // R = 2 (n.L) n - L = (-sin, 0, cos): R.V = cos theta; H = (L + V) / |L + V|: n.H = cos(theta / 2).
    EXPECT_NEAR(p.specular.x, 2.0 * std::pow(std::cos(theta), 8.0), 1e-14);
    EXPECT_NEAR(b.specular.x, 2.0 * std::pow(std::cos(theta / 2), 8.0), 1e-14);
  }
}

TEST(Shading, TwoSidedTurnsTheNormalToTheViewer) {
  const Illumination two = illuminationOf(lighting("phong", {directional({0, 0, -1})}), kZ);
  LightingSpec one = lighting("phong", {directional({0, 0, -1})});
  one.two_sided = false;
  const Illumination single = illuminationOf(one, kZ);
  // The gradient's normal points away from the eye and the light.
  const LightFactors t = lightFactors(two, -kZ, glm::dvec3(0.0), kZ), s = lightFactors(single, -kZ, glm::dvec3(0.0), kZ);
  EXPECT_NEAR(t.diffuse.x, 0.05 + 0.5, 1e-15);
  EXPECT_NEAR(t.specular.x, 2.0, 1e-15);
  EXPECT_NEAR(s.diffuse.x, 0.05, 1e-15);  // lit from behind: ambient only
  EXPECT_EQ(s.specular, glm::dvec3(0.0));
}

TEST(Shading, LightBehindTheSurfaceGivesNoSpecular) {
  // The eye sees the front, the light is behind it (n.L < 0 after the turn).
  const Illumination il = illuminationOf(lighting("phong", {directional({0, 0, 1})}), kZ);
  const LightFactors f = lightFactors(il, kZ, glm::dvec3(0.0), kZ);
  EXPECT_NEAR(f.diffuse.x, 0.05, 1e-15);
  EXPECT_EQ(f.specular, glm::dvec3(0.0));
}

TEST(Shading, PointLightsAndTheHeadlight) {
  LightingSpec l = lighting("lambert", {{"point", {0, 3, 4}, glm::dvec3(1.0)}, {"headlight", {}, {0.5, 0.5, 0.5}}});
  const glm::dvec3 w = glm::normalize(glm::dvec3(0, 1, 1));
  const Illumination il = illuminationOf(l, w);
  ASSERT_TRUE(il.hasPointLights());
  // At the origin, normal z: the point light is at (0, 3, 4)/5 from it, the headlight along w.
  const LightFactors f = lightFactors(il, kZ, glm::dvec3(0.0), kZ);
  EXPECT_NEAR(f.diffuse.x, 0.05 + 0.5 * (4.0 / 5.0) + 0.5 * 0.5 * w.z, 1e-15);
  // At (0, 0, 4) the point light lies along the y axis from the point: n.L = 0.
  const LightFactors g = lightFactors(il, kZ, glm::dvec3(0, 0, 4), kZ);
  EXPECT_NEAR(g.diffuse.x, 0.05 + 0.5 * 0.5 * w.z, 1e-15);
  // Bounds over every normal and position.
  EXPECT_NEAR(il.maxDiffuse().x, 0.05 + 0.5 * 1.5, 1e-15);
  EXPECT_EQ(il.maxSpecular(), glm::dvec3(0.0));
}

TEST(Shading, GradientNormalAndTheFloor) {
  const std::optional<glm::dvec3> n = gradientNormal({0, 0, 2}, 1.0);
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, glm::dvec3(0, 0, -1));  // -grad s / |grad s|
  EXPECT_FALSE(gradientNormal({0, 0, 1}, 1.0));  // |grad s| <= floor: unshaded
  EXPECT_FALSE(gradientNormal({0, 0, 0}, 0.0));
}

TEST(Shading, ShadedColourOfBothGlows) {
  const LightFactors f{{0.5, 1.0, 2.0}, {0.1, 0.2, 0.3}};
  // williams_max: g = kappa tau, so kappa D + S gives g D + tau S.
  EXPECT_EQ(shadedColor({1, 1, 1}, 4.0, f, Glow::WilliamsMax), glm::dvec3(0.6, 1.2, 2.3));
  // wilhelms_van_gelder: g = c, so c D + tau S.
  EXPECT_EQ(shadedColor({1, 1, 1}, 4.0, f, Glow::WilhelmsVanGelder), glm::dvec3(0.9, 1.8, 3.2));
  EXPECT_EQ(surfaceColor({1, 0.5, 0}, f), glm::dvec3(0.6, 0.7, 0.3));
}

// A quadratic gradient along a piece, evaluated directly (not by de Casteljau).
glm::dvec3 gradientAt(const bernstein::Poly<glm::dvec3, 3>& g, double x) {
  return (1 - x) * (1 - x) * g[0] + 2 * x * (1 - x) * g[1] + x * x * g[2];
}

TEST(Shading, BreaksAreWhereTheLightingIsNotSmooth) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const char* model : {"phong", "blinn_phong"}) {
    LightingSpec l = lighting(model, {directional({u(rng), u(rng), -1}), {"point", {0.2, -0.3, 0.4}, glm::dvec3(1.0)}});
    l.gradient_floor = 0.8;
    const Illumination il = illuminationOf(l, kZ);
    int found = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const bernstein::Poly<glm::dvec3, 3> g{glm::dvec3(u(rng), u(rng), u(rng)), glm::dvec3(u(rng), u(rng), u(rng)),
                                             glm::dvec3(u(rng), u(rng), u(rng))};
      const glm::dvec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng)), v = glm::normalize(glm::dvec3(u(rng), u(rng), 2));
      std::vector<double> breaks;
      shadingBreaks(il, g, p0, p1, v, breaks);
      // The functions whose zeros are breaks, written out here.
      const glm::dvec3 L0 = il.lights[0].vector;
      auto functions = [&](double x) {
        const glm::dvec3 gx = gradientAt(g, x), px = p0 + x * (p1 - p0);
        std::vector<double> f = {glm::dot(gx, v), glm::dot(gx, gx) - 0.64, glm::dot(gx, L0),
                                 glm::dot(gx, il.lights[1].vector - px)};
        if (std::string(model) == "phong")
          f.push_back(2 * glm::dot(gx, L0) * glm::dot(gx, v) - glm::dot(L0, v) * glm::dot(gx, gx));
        else
          f.push_back(glm::dot(gx, L0 + v));
        return f;
      };
      for (double x : breaks) {
        ASSERT_GT(x, 0);
        ASSERT_LT(x, 1);
        double smallest = INFINITY;
        for (double f : functions(x)) smallest = std::min(smallest, std::fabs(f));
        EXPECT_LT(smallest, 1e-12) << "break at " << x << " is no function's root";
      }
      const int n = 4000;
      std::vector<double> prev = functions(0.5 / n);
      for (int i = 1; i < n; ++i) {
        const double x = (i + 0.5) / n;
        const std::vector<double> cur = functions(x);
        for (size_t k = 0; k < cur.size(); ++k)
          if ((prev[k] < 0) != (cur[k] < 0)) {
            ++found;
            bool near = false;
            for (double b : breaks) near = near || (b >= x - 1.0 / n && b <= x);
            EXPECT_TRUE(near) << "sign change of function " << k << " near " << x << " has no break";
          }
        prev = cur;
      }
    }
    EXPECT_GT(found, 200);  // the trials do cross the breaks
  }
}

}  // namespace
}  // namespace vkvr
