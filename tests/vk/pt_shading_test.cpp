// The projected-tetrahedra renderer's lighting (issue 20) against answers
// known independently of it: a uniformly lit slab, whose one normal makes
// the shaded image the unshaded one with the colours replaced by the shaded
// colours worked out here (specs/README.md's g_shaded = g D + tau S), and the
// exact CPU integrator (tests/exact/shaded_scenes_test.cpp checks it against
// closed forms and quadrature) on flat-shaded tets (every tet its own
// gradient) and on SPX, for every illumination model, one- and two-sided,
// both glows and projections, with gradient_floor. All-exact settings must
// agree to the bound of the unshaded images (pt_renderer_test.cpp's
// MatchesExact: 1e-4 per channel).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "exact/exact_integrator.h"
#include "pt_test_scenes.h"
#include "util/error.h"
#include "vk/pt/approximations.h"

namespace vkvr {
namespace {

using test::cubeSpec;
using test::cubeVolume;
using test::difference;
using test::lighting;
using test::point;

constexpr double kExactBound = 1e-4;  // pt_renderer_test.cpp's MatchesExact, unshaded
const glm::dvec3 kColor{0.8, 0.5, 0.3};
constexpr double kTau = 1.3;

ImageRGBA renderPt(const Spec& spec, const std::vector<Volume>& vols, const pt::Approximations& a = {}) {
  return test::renderer()->render(spec, vols, a).image;
}
ImageRGBA renderExactImage(const Spec& spec, const std::vector<Volume>& vols) {
  ExactOptions o;
  o.threads = 2;
  return renderExact(spec, vols, o);
}

// A volume of grid 0 (what lighting shades), the spec naming that grid.
Volume litVolume(Volume v) {
  v.grid = 0;
  return v;
}
Spec litSpec(Projection projection, int size, const LightingSpec& lighting) {
  Spec s = cubeSpec(projection, size);
  s.dataset.grids.resize(1);
  s.lighting = lighting;
  return s;
}

const char* kModels[] = {"lambert", "phong", "blinn_phong"};

// s = 0.5 - 0.2 z: grad s = (0, 0, -0.2), n = (0, 0, 1) in every tet, facing
// the eye; a directional light along dir. Orthographic, so the view vector is
// the camera's w everywhere: D and S are one value, and the shaded image is
// the unshaded one of a table whose colour is the shaded colour
// (williams_max: kappa D + S; wilhelms_van_gelder: c D + tau S).
TEST(PtShading, UniformlyLitSlabIsTheUnshadedImageOfTheShadedColour) {
  VKVR_REQUIRE_VULKAN();
  const glm::dvec3 dir(0.3, -0.2, -1), lightColor(1, 0.9, 0.8);
  const Volume v = litVolume(cubeVolume(2, [](const glm::dvec3& p) { return 0.5 - 0.2 * p.z; }));
  for (const char* model : kModels)
    for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
      SCOPED_TRACE(std::string(model) + (glow == Glow::WilliamsMax ? " williams_max" : " wilhelms_van_gelder"));
      Spec spec = litSpec(Projection::Orthographic, 32, lighting(model, {{"directional", dir, lightColor}}));
      spec.transfer_function.points = {point(-10, kColor, kTau), point(10, kColor, kTau)};
      spec.optical_model.glow = glow;
      // D and S by hand: n = (0, 0, 1), L = -dir/|dir|, V = w.
      const glm::dvec3 n(0, 0, 1), L = -glm::normalize(dir), V = glm::normalize(spec.view.eye - spec.view.look_at);
      const MaterialSpec& m = spec.lighting.material;
      const double nl = glm::dot(n, L);
      const glm::dvec3 D = m.ambient * spec.lighting.ambient + m.diffuse * nl * lightColor;
      double sigma = 0;
      if (std::string(model) == "phong") sigma = glm::dot(2 * nl * n - L, V);
      if (std::string(model) == "blinn_phong") sigma = glm::dot(n, glm::normalize(L + V));
      const glm::dvec3 S = m.specular * std::pow(sigma, m.specular_power) * lightColor;
      const glm::dvec3 shaded = kColor * D + (glow == Glow::WilliamsMax ? 1.0 : kTau) * S;
      Spec unlit = spec;
      unlit.lighting = LightingSpec{};
      unlit.transfer_function.points = {point(-10, shaded, kTau), point(10, shaded, kTau)};
      const ImageRGBA image = renderPt(spec, {v});
      const auto d = difference(image, renderPt(unlit, {v}));
      EXPECT_GT(d.pixels, 200);
      EXPECT_LE(d.maxAbs, 2e-6) << "mean " << d.meanAbs;
      EXPECT_LE(difference(image, renderExactImage(spec, {v})).maxAbs, kExactBound);
    }
}

// A non-linear field (test::bendingField): every tet has its own gradient,
// so the image is lit piecewise (discontinuous across faces), with two
// directional lights and a headlight.
std::vector<Volume> bendingScene(int n = 4) { return {litVolume(cubeVolume(n, test::bendingField))}; }
using test::bendingTransfer;
const std::vector<LightingSpec::Light> kLights = {{"directional", {0.3, -0.2, -1}, {1.0, 0.9, 0.8}},
                                                  {"directional", {-0.6, 0.5, 0.4}, {0.2, 0.3, 0.5}},
                                                  {"headlight", {}, {0.4, 0.4, 0.4}}};

struct FlatCase {
  const char* model;
  Projection projection;
  bool twoSided;
  Glow glow;
};
class FlatShadedTets : public ::testing::TestWithParam<FlatCase> {};

TEST_P(FlatShadedTets, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  const FlatCase c = GetParam();
  Spec spec = litSpec(c.projection, 48, lighting(c.model, kLights, c.twoSided));
  bendingTransfer(spec);
  spec.optical_model.glow = c.glow;
  const auto vols = bendingScene();
  const pt::PtResult pt = test::renderer()->render(spec, vols, {});
  const auto d = difference(pt.image, renderExactImage(spec, vols));
  EXPECT_GT(d.pixels, 800);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  // Both pipelines drew lit tets, and the lighting changed the picture.
  EXPECT_GT(pt.stats.simpleTets, 0);
  EXPECT_LT(pt.stats.simpleTets, pt.stats.tets - pt.stats.culledTets);
  Spec unlit = spec;
  unlit.lighting = LightingSpec{};
  EXPECT_GT(difference(pt.image, renderPt(unlit, vols)).maxAbs, 0.05);
  if (!c.twoSided) {  // some faces look away from the eye: one-sided, only ambient light lights them
    Spec twoSided = spec;
    twoSided.lighting.two_sided = true;
    EXPECT_GT(difference(pt.image, renderPt(twoSided, vols)).maxAbs, 0.01);
  }
  std::printf("%s %s %s %s: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n", c.model,
              c.projection == Projection::Perspective ? "perspective" : "orthographic",
              c.twoSided ? "two-sided" : "one-sided", c.glow == Glow::WilliamsMax ? "williams_max" : "wilhelms_van_gelder",
              d.maxAbs, d.meanAbs, (long long)d.pixels);
}

std::vector<FlatCase> flatCases() {
  std::vector<FlatCase> cases;
  for (const char* model : kModels)
    for (Projection p : {Projection::Orthographic, Projection::Perspective})
      for (bool twoSided : {true, false})
        for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) cases.push_back({model, p, twoSided, glow});
  return cases;
}
INSTANTIATE_TEST_SUITE_P(Settings, FlatShadedTets, ::testing::ValuesIn(flatCases()));

// One tetrahedron, lit from the side: its one gradient, solved here, and the
// exact integrator.
TEST(PtShading, OneFlatShadedTetAgreesWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  Volume v;
  v.mesh.points = {{-1, -1, -1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  v.mesh.tets = {{0, 1, 2, 3}};
  if (signedVolume(v.mesh.points[0], v.mesh.points[1], v.mesh.points[2], v.mesh.points[3]) < 0) std::swap(v.mesh.tets[0][2], v.mesh.tets[0][3]);
  v.scalar = {0.2, 0.5, 0.3, 0.8};
  v.location = FieldLocation::Vertex;
  v.topology = buildTopology(v.mesh);
  v = litVolume(v);
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = litSpec(p, 48, lighting("phong", {{"directional", {1, 0.2, -0.3}, {1, 1, 1}}}));
    bendingTransfer(spec);
    const ImageRGBA pt = renderPt(spec, {v});
    const auto d = difference(pt, renderExactImage(spec, {v}));
    EXPECT_GT(d.pixels, 300);
    EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  }
}

// gradient_floor: tets whose |grad s| is at most the floor are unshaded. At
// the median gradient about half are; above the largest, none is lit, and
// the lit pipelines then give the unlit image bit for bit (D = 1, S = 0).
TEST(PtShading, GradientFloorLeavesWeakGradientsUnshaded) {
  VKVR_REQUIRE_VULKAN();
  const auto vols = bendingScene();
  std::vector<double> mags;
  for (const glm::dvec3& g : tetGradients(vols[0].mesh, vols[0].scalar)) mags.push_back(glm::length(g));
  std::sort(mags.begin(), mags.end());
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = litSpec(p, 48, lighting("blinn_phong", kLights));
    bendingTransfer(spec);
    spec.lighting.gradient_floor = mags[mags.size() / 2];
    const ImageRGBA half = renderPt(spec, vols);
    const auto d = difference(half, renderExactImage(spec, vols));
    EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
    Spec unlit = spec;
    unlit.lighting = LightingSpec{};
    const ImageRGBA plain = renderPt(unlit, vols);
    EXPECT_GT(difference(half, plain).maxAbs, 0.05);
    spec.lighting.gradient_floor = 2 * mags.back();
    EXPECT_EQ(difference(renderPt(spec, vols), plain).maxAbs, 0.0);
  }
}

// SPX, the seed paper's data set, under VTK's default light (a headlight)
// with phong, seen orthographically (specs/spx.json) and in perspective.
TEST(PtShading, SpxUnderAHeadlightWithPhongAgreesWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = loadSpec(std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / "spx.json");
  spec.lighting = lighting("phong", {{"headlight", {}, {1, 1, 1}}});
  spec.lighting.ambient = {0.3, 0.3, 0.3};
  spec.image.width = spec.image.height = 96;
  const std::vector<Volume> vols = loadVolumes(spec);
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    SCOPED_TRACE(p == Projection::Perspective ? "perspective" : "orthographic");
    if (p == Projection::Perspective) {
      spec.view.projection = p;
      spec.view.view_plane_distance = 1.0;
      const double h = 5.96 / glm::length(spec.view.eye - spec.view.look_at);
      spec.view.left = spec.view.bottom = -h;
      spec.view.right = spec.view.top = h;
    }
    const ImageRGBA pt = renderPt(spec, vols);
    const auto d = difference(pt, renderExactImage(spec, vols));
    EXPECT_GT(d.pixels, 2500);
    EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
    Spec unlit = spec;
    unlit.lighting = LightingSpec{};
    EXPECT_GT(difference(pt, renderPt(unlit, vols)).maxAbs, 0.05);
    std::printf("SPX headlight phong %s: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
                p == Projection::Perspective ? "perspective" : "orthographic", d.maxAbs, d.meanAbs, (long long)d.pixels);
  }
}

// point_light=centroid: each tet lit from its centroid. The direction to
// the light is then off by at most the tet's size over its distance to the
// light, so against the exact integrator (which integrates the varying
// factor) the error shrinks with the tets: halving their size about halves it.
TEST(PtShading, CentroidPointLightErrorShrinksWithTheTets) {
  VKVR_REQUIRE_VULKAN();
  const pt::Approximations centroid = pt::parseApproximations({{"point_light", "centroid"}});
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    SCOPED_TRACE(p == Projection::Perspective ? "perspective" : "orthographic");
    Spec spec = litSpec(p, 48, lighting("phong", {{"point", {0.5, 1.5, 2.0}, {1, 1, 1}}, kLights[2]}));
    spec.transfer_function.points = {point(-10, kColor, kTau), point(10, kColor, kTau)};
    double error[3];
    for (int k = 0; k < 3; ++k) {
      const int n = 2 << k;  // 2, 4, 8 cells a side
      const std::vector<Volume> vols = {litVolume(cubeVolume(n, [](const glm::dvec3& q) { return 0.5 - 0.2 * q.z + 0.1 * q.x; }))};
      const auto d = difference(renderPt(spec, vols, centroid), renderExactImage(spec, vols));
      error[k] = d.maxAbs;
      std::printf("point_light=centroid, %d^3 cells: max abs %.3g, mean abs %.3g\n", n, d.maxAbs, d.meanAbs);
    }
    EXPECT_GT(error[0], 1e-3);  // the approximation shows
    EXPECT_LT(error[1], 0.7 * error[0]);
    EXPECT_LT(error[2], 0.7 * error[1]);
  }
}

// What PT cannot shade exactly is refused, naming the key.
TEST(PtShading, RefusesPointLightsAndShadedIntegralsItCannotForm) {
  VKVR_REQUIRE_VULKAN();
  const auto vols = bendingScene(1);
  Spec spec = litSpec(Projection::Orthographic, 8, lighting("lambert", {kLights[0], {"point", {0, 0, 3}, {1, 1, 1}}}));
  bendingTransfer(spec);
  const auto refusal = [&](const Spec& s, const pt::Approximations& a) {
    try {
      renderPt(s, vols, a);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("rendered");
  };
  EXPECT_NE(refusal(spec, {}).find("/lighting/lights/1/type"), std::string::npos) << refusal(spec, {});
  EXPECT_EQ(refusal(spec, pt::parseApproximations({{"point_light", "centroid"}})), "rendered");
  spec.lighting.lights.pop_back();
  spec.optical_model.model = OpticalModel::EmissionOnly;
  for (const char* integration : {"preint:32", "gouraud"}) {
    const std::string why = refusal(spec, pt::parseApproximations({{"integration", integration}}));
    EXPECT_NE(why.find("/renderer/approximations/integration"), std::string::npos) << why;
  }
  spec.optical_model.model = OpticalModel::AbsorptionEmission;
  EXPECT_EQ(refusal(spec, pt::parseApproximations({{"integration", "preint:32"}})), "rendered");
}

}  // namespace
}  // namespace vkvr
