// The ray marcher's lighting (issue 20, docs/raymarch.md "Shading") against
// answers known independently of it: the exact CPU integrator
// (tests/exact/shaded_scenes_test.cpp checks it against closed forms and
// quadrature) on a lit, genuinely trilinear field for every illumination
// model, directional lights and headlights, both projections and glows,
// placed and rectilinear lattices, point lights and gradient_floor; the
// gradient approximations where their answer is known (a linear field, where
// every difference quotient is exact; a quadratic one, where central
// differences are exact and the interpolant's own gradient is a staircase);
// and the fixed-step and per-voxel approximations converging as they refine.
// step=cells with gradient=analytic, shading=per_sample must agree with the
// exact integrator to the bound of the unshaded images
// (raymarch_renderer_test.cpp's TrilinearField.CellsMatchTheExactIntegrator:
// 1e-4 per channel).
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "exact/exact_integrator.h"
#include "pt_test_scenes.h"
#include "raymarch_test_scenes.h"
#include "util/error.h"
#include "vk/raymarch/approximations.h"

namespace vkvr {
namespace {

using test::cubeSpec;
using test::difference;
using test::lighting;
using test::tilted;
using test::bentField;
using test::bentTransfer;
using test::point;

constexpr double kExactBound = 1e-4;

raymarch::Approximations approx(const std::map<std::string, std::string>& kv) { return raymarch::parseApproximations(kv); }
ImageRGBA march(const Spec& spec, const std::vector<Volume>& vols, const raymarch::Approximations& a = {}) {
  return test::raymarcher()->render(spec, vols, a).image;
}
ImageRGBA exactImage(const Spec& spec, const std::vector<Volume>& vols) {
  ExactOptions o;
  o.threads = 2;
  return renderExact(spec, vols, o);
}

// A lattice volume of grid 0 (what lighting shades).
Volume litLattice(std::array<int, 3> n, const std::function<double(const glm::dvec3&)>& field, bool rectilinear = false,
                  const glm::dmat4& placement = glm::dmat4(1.0)) {
  Volume v = test::latticeVolume(n, field, rectilinear, placement);
  v.grid = 0;
  return v;
}

Spec litSpec(Projection projection, int size, const LightingSpec& l) {
  Spec s = cubeSpec(projection, size);
  s.renderer.method = "raymarch";
  s.dataset.grids.resize(1);
  s.dataset.grids[0].interpolation = "trilinear";
  s.lighting = l;
  return s;
}

const std::vector<LightingSpec::Light> kDirectional = {{"directional", {0.3, -0.2, -1}, {1.0, 0.9, 0.8}},
                                                       {"directional", {-0.6, 0.5, 0.4}, {0.2, 0.3, 0.5}}};
const std::vector<LightingSpec::Light> kHeadlight = {{"headlight", {}, {1.0, 1.0, 1.0}}};

// Per-channel differences over every pixel the volume covers in either image:
// alpha > 0 or, emission only (alpha 0), a colour that is not the background.
test::Difference compare(const ImageRGBA& a, const ImageRGBA& b, const glm::dvec3& background) {
  test::Difference d;
  double sum = 0;
  const auto covered = [&](const float* p) {
    return p[3] > 0 || std::fabs(p[0] - background.r) + std::fabs(p[1] - background.g) + std::fabs(p[2] - background.b) > 1e-6;
  };
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const float *p = a.at(x, y), *q = b.at(x, y);
      if (!covered(p) && !covered(q)) continue;
      ++d.pixels;
      for (int c = 0; c < 4; ++c) {
        d.maxAbs = std::max(d.maxAbs, std::fabs(double(p[c]) - double(q[c])));
        sum += std::fabs(double(p[c]) - double(q[c]));
      }
    }
  d.meanAbs = d.pixels ? sum / (4.0 * d.pixels) : 0;
  return d;
}

// The worst channel error against the exact integrator, printed; the image
// is lit (it differs from the unlit one).
double expectExact(const Spec& spec, const std::vector<Volume>& vols, const std::string& what, int minPixels = 200) {
  const ImageRGBA rm = march(spec, vols);
  const auto d = compare(rm, exactImage(spec, vols), spec.background.color);
  EXPECT_GT(d.pixels, minPixels) << what;
  EXPECT_LE(d.maxAbs, kExactBound) << what << " mean " << d.meanAbs;
  Spec unlit = spec;
  unlit.lighting = LightingSpec{};
  EXPECT_GT(compare(rm, march(unlit, vols), spec.background.color).maxAbs, 0.02) << what;
  std::printf("%s: raymarch vs exact max abs %.3g, mean abs %.3g over %lld pixels\n", what.c_str(), d.maxAbs, d.meanAbs,
              (long long)d.pixels);
  return d.maxAbs;
}

struct LitCase {
  const char* model;
  bool headlight;
  Projection projection;
  Glow glow;
};
std::string litCaseName(const ::testing::TestParamInfo<LitCase>& info) {
  const LitCase& c = info.param;
  return std::string(c.model) + (c.headlight ? "_headlight_" : "_directional_") +
         (c.projection == Projection::Perspective ? "perspective_" : "orthographic_") +
         (c.glow == Glow::WilliamsMax ? "williams_max" : "wilhelms_van_gelder");
}
class LitTrilinearField : public ::testing::TestWithParam<LitCase> {};

// step=cells, gradient=analytic, shading=per_sample (the defaults) is exact.
TEST_P(LitTrilinearField, CellsMatchTheExactIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  const LitCase c = GetParam();
  Spec spec = litSpec(c.projection, 32, lighting(c.model, c.headlight ? kHeadlight : kDirectional));
  bentTransfer(spec);
  spec.optical_model.glow = c.glow;
  expectExact(spec, {litLattice({6, 7, 5}, bentField)}, litCaseName({c, 0}));
}

std::vector<LitCase> litCases() {
  std::vector<LitCase> cases;
  for (const char* model : {"lambert", "phong", "blinn_phong"})
    for (bool headlight : {false, true})
      for (Projection p : {Projection::Orthographic, Projection::Perspective})
        for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) cases.push_back({model, headlight, p, glow});
  return cases;
}
INSTANTIATE_TEST_SUITE_P(Settings, LitTrilinearField, ::testing::ValuesIn(litCases()), litCaseName);

// The gradient goes from the march's space to the world: placed (rotated,
// scaled per axis) and rectilinear lattices, one-sided lighting, emission only.
TEST(RaymarchShading, PlacedRectilinearOneSidedAndEmissionOnlyMatchTheExactIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  for (bool rectilinear : {false, true})
    for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
      Spec spec = litSpec(p, 32, lighting("phong", kDirectional, /*twoSided=*/false));
      bentTransfer(spec);
      const std::vector<Volume> vols = {litLattice({6, 7, 5}, bentField, rectilinear, tilted())};
      const std::string name = std::string(rectilinear ? "rectilinear" : "regular") + " placed " +
                               (p == Projection::Perspective ? "perspective" : "orthographic");
      expectExact(spec, vols, name + " one-sided phong");
      spec.optical_model.model = OpticalModel::EmissionOnly;
      spec.lighting.two_sided = true;
      spec.lighting.model = "blinn_phong";
      expectExact(spec, vols, name + " emission_only blinn_phong");
    }
}

// Point lights: the direction to the light at every Gauss node (per sample,
// natural in a ray marcher), so they are drawn, not refused.
TEST(RaymarchShading, PointLightsMatchTheExactIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = litSpec(p, 32,
                        lighting("phong", {{"point", {1.5, 1.2, 2.0}, {1.0, 0.9, 0.7}}, {"point", {-0.3, -0.2, 0.4}, {0.3, 0.3, 0.5}}}));
    bentTransfer(spec);
    expectExact(spec, {litLattice({6, 7, 5}, bentField)},
                std::string("point lights ") + (p == Projection::Perspective ? "perspective" : "orthographic"));
  }
}

// gradient_floor: at the median |grad s| of the samples some of the volume is
// unshaded, exactly as the exact integrator leaves it; above every gradient
// nothing is lit and the image is the unlit one (to float: the lit march
// cuts its pieces more finely).
TEST(RaymarchShading, GradientFloorLeavesWeakGradientsUnshaded) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec spec = litSpec(Projection::Perspective, 32, lighting("blinn_phong", kDirectional));
  bentTransfer(spec);
  const std::vector<Volume> vols = {litLattice({6, 7, 5}, bentField)};
  spec.lighting.gradient_floor = 0.45;
  expectExact(spec, vols, "gradient_floor 0.45");
  Spec unlit = spec;
  unlit.lighting = LightingSpec{};
  spec.lighting.gradient_floor = 100;
  EXPECT_LE(difference(march(spec, vols), march(unlit, vols)).maxAbs, 2e-6);
}

// A linear field: every difference quotient of its samples is its gradient,
// so central, sobel and per_voxel lighting (directional lights: D and S the
// same at every voxel) give the analytic image, to float; with fixed steps too.
TEST(RaymarchShading, OnALinearFieldEveryGradientIsTheAnalyticOne) {
  VKVR_REQUIRE_RAYMARCHER();
  const auto linear = [](const glm::dvec3& p) { return 0.5 + 0.12 * p.x - 0.08 * p.y + 0.15 * p.z; };
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = litSpec(p, 32, lighting("phong", kDirectional));
    spec.transfer_function.points = {point(0.2, {0.1, 0.2, 0.9}, 0.6), point(0.5, {0.9, 0.3, 0.1}, 1.5),
                                     point(0.8, {0.5, 0.8, 0.6}, 0.9)};
    const std::vector<Volume> vols = {litLattice({5, 6, 5}, linear, false, tilted())};
    for (const char* step : {"cells", "0.5vox"}) {
      const std::map<std::string, std::string> base = {{"step", step}};
      const ImageRGBA analytic = march(spec, vols, approx(base));
      if (std::string(step) == "cells") expectExact(spec, vols, "linear field", 200);
      for (const auto& [g, s] : std::vector<std::pair<std::string, std::string>>{
               {"central", "per_sample"}, {"sobel", "per_sample"}, {"central", "per_voxel"}, {"sobel", "per_voxel"}}) {
        auto kv = base;
        kv["gradient"] = g;
        kv["shading"] = s;
        const auto d = difference(march(spec, vols, approx(kv)), analytic);
        EXPECT_GT(d.pixels, 200);
        EXPECT_LE(d.maxAbs, 2e-6) << step << " " << g << " " << s;
        std::printf("linear field, step=%s gradient=%s shading=%s: max abs %.3g from analytic\n", step, g.c_str(),
                    s.c_str(), d.maxAbs);
      }
    }
  }
}

// A quadratic field s = a + b x^2 + c z: central differences of its samples
// are exact (2 b x at every voxel), and so are those of its interpolant one
// cell either side of any point (the interpolant of x^2 shifted by a cell
// differs by 4 h x), while the interpolant's own gradient is the staircase
// b (x_i + x_i+1) per cell. So away from the faces (where the voxels'
// differences are one-sided) central and sobel light the volume alike, to
// float, and the analytic (exact) image differs from them by an amount that
// halves with the cells.
TEST(RaymarchShading, OnAQuadraticFieldCentralAndSobelAgreeAndAnalyticIsTheStaircase) {
  VKVR_REQUIRE_RAYMARCHER();
  const auto quadratic = [](const glm::dvec3& p) { return 0.3 + 0.25 * p.x * p.x + 0.2 * p.z; };
  Spec spec = litSpec(Projection::Orthographic, 40, lighting("lambert", {{"directional", {-1, 0.2, -0.4}, {1, 1, 1}}}));
  spec.view.eye = {0, 0, 5};
  spec.transfer_function.points = {point(0.0, {0.9, 0.7, 0.4}, 0.8), point(1.0, {0.4, 0.8, 0.9}, 0.8)};
  double previous = 0;
  for (int n : {9, 17, 33}) {
    const std::vector<Volume> vols = {litLattice({n, n, n}, quadratic)};
    const ImageRGBA central = march(spec, vols, approx({{"gradient", "central"}}));
    const ImageRGBA sobel = march(spec, vols, approx({{"gradient", "sobel"}}));
    const ImageRGBA analytic = march(spec, vols);
    // The pixels whose rays (along -z) stay two cells inside the x faces.
    const double h = 2.0 / (n - 1), window = 1.5, px = 2 * window / spec.image.width;
    double centralSobel = 0, staircase = 0;
    for (int j = 0; j < central.height; ++j)
      for (int i = 0; i < central.width; ++i) {
        const double x = -window + (i + 0.5) * px, y = window - (j + 0.5) * px;
        if (std::fabs(x) > 1 - 2 * h || std::fabs(y) > 1) continue;
        for (int c = 0; c < 3; ++c) {
          centralSobel = std::max(centralSobel, double(std::fabs(central.at(i, j)[c] - sobel.at(i, j)[c])));
          staircase = std::max(staircase, double(std::fabs(central.at(i, j)[c] - analytic.at(i, j)[c])));
        }
      }
    std::printf("quadratic field, %d^3: central vs sobel %.3g, central vs analytic %.3g\n", n, centralSobel, staircase);
    EXPECT_LE(centralSobel, 2e-6) << n;
    EXPECT_GT(staircase, 1e-3) << n;
    if (previous > 0) {
      EXPECT_LT(staircase, 0.65 * previous) << n;
    }
    previous = staircase;
  }
}

// The approximations converge: fixed steps shade at their samples and
// approach step=cells as the step shrinks (riemann, trapezoid, preint:N);
// per_voxel approaches per_sample (with the same gradient) as the cells
// shrink, on average (it smears the two-sided turn and the diffuse kink over
// a cell, so its largest error shrinks slowly).
TEST(RaymarchShading, FixedStepsAndPerVoxelShadingConverge) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec spec = litSpec(Projection::Perspective, 32, lighting("phong", kDirectional));
  bentTransfer(spec);
  const std::vector<Volume> vols = {litLattice({6, 7, 5}, bentField)};
  const ImageRGBA cells = march(spec, vols);
  for (const char* integration : {"riemann", "trapezoid", "preint:256"}) {
    double previous = 0;
    for (const char* step : {"0.4vox", "0.1vox", "0.025vox"}) {
      const double d = difference(march(spec, vols, approx({{"step", step}, {"integration", integration}})), cells).maxAbs;
      std::printf("step=%s integration=%s: max abs %.3g from step=cells\n", step, integration, d);
      if (previous > 0) {
        EXPECT_LT(d, 0.7 * previous) << integration << " " << step;
      }
      previous = d;
    }
    EXPECT_LT(previous, 0.02) << integration;
  }
  const auto smooth = [](const glm::dvec3& p) { return 0.5 + 0.3 * std::sin(1.1 * p.x + 0.3) * std::cos(0.8 * p.y) + 0.1 * p.z; };
  for (const char* gradient : {"central", "sobel"}) {
    double previous = 0;
    for (int n : {5, 9, 17}) {
      const std::vector<Volume> v = {litLattice({n, n, n}, smooth)};
      const auto diff = difference(march(spec, v, approx({{"gradient", gradient}, {"shading", "per_voxel"}})),
                                   march(spec, v, approx({{"gradient", gradient}})));
      const double d = diff.meanAbs;
      std::printf("gradient=%s %d^3: per_voxel vs per_sample mean abs %.3g, max abs %.3g\n", gradient, n, d, diff.maxAbs);
      EXPECT_GT(d, 0.0);
      if (previous > 0) {
        EXPECT_LT(d, 0.7 * previous) << gradient << " " << n;
      }
      previous = d;
    }
  }
}

TEST(RaymarchShading, RefusesShadedIntegralsItCannotForm) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec spec = litSpec(Projection::Orthographic, 16, lighting("lambert", kHeadlight));
  bentTransfer(spec);
  spec.optical_model.model = OpticalModel::EmissionOnly;
  try {
    march(spec, {litLattice({5, 5, 5}, bentField)}, approx({{"step", "0.5vox"}, {"integration", "preint:64"}}));
    ADD_FAILURE() << "not refused";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/renderer/approximations/integration"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("absorption_emission"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vkvr
