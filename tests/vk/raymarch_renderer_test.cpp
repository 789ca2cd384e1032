// The ray marcher against independently known images: closed forms of a
// homogeneous lattice (ray-box lengths, the sample counts of each sampling
// rule), a linear field (one linear piece per ray, integratePiece), a
// brute-force march of genuinely trilinear fields, and the expected
// direction and size of every approximation's change.
#include <cmath>
#include <cstdio>
#include <tuple>

#include <gtest/gtest.h>

#include <filesystem>

#include "camera/camera.h"
#include "exact/exact_integrator.h"
#include "optics/optics.h"
#include "pt_test_scenes.h"
#include "raymarch_test_scenes.h"
#include "util/error.h"
#include "vk/context.h"
#include "vk/raymarch/approximations.h"
#include "vk/raymarch/jitter_pattern.h"

namespace vkvr {
namespace {

using test::cubeSpec;
using test::difference;
using test::latticeVolume;
using test::bentField;
using test::bentTransfer;
using test::point;
using test::tilted;

raymarch::Approximations approx(const std::map<std::string, std::string>& kv) { return raymarch::parseApproximations(kv); }

raymarch::RaymarchResult march(const Spec& spec, const std::vector<Volume>& vols, const raymarch::Approximations& a = {}) {
  return test::raymarcher()->render(spec, vols, a);
}

// The largest per-channel error of the image against expected(ray, pixel),
// over pixels whose ray meets the volume; pixels where skip() says so are
// left out. Returns (max error, pixels compared).
template <class Expected, class Skip>
std::pair<double, int> worstPixel(const ImageRGBA& img, const Spec& spec, const Volume& v, Expected expected, Skip skip) {
  const Camera cam(spec.view, spec.image);
  double worst = 0;
  int compared = 0;
  for (int j = 0; j < img.height; ++j)
    for (int i = 0; i < img.width; ++i) {
      const glm::dvec2 s = cam.samplePosition(i, j);
      const Ray ray = cam.rayThrough(s.x, s.y);
      const auto [t0, t1] = test::boxInterval(v, ray);
      if (!(t1 > t0) || skip(ray, t0, t1, i, j)) continue;
      const glm::dvec4 e = expected(ray, t0, t1, i, j);
      const float* p = img.at(i, j);
      for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(p[c] - e[c]));
      ++compared;
    }
  return {worst, compared};
}
template <class Expected>
std::pair<double, int> worstPixel(const ImageRGBA& img, const Spec& spec, const Volume& v, Expected expected) {
  return worstPixel(img, spec, v, expected, [](const Ray&, double, double, int, int) { return false; });
}

// A homogeneous medium seen through a piece of length L (Williams-Max glow):
// colour c (1 - T) + background T, alpha 1 - T.
glm::dvec4 homogeneousPixel(const glm::dvec3& c, double T, const glm::dvec3& bg) {
  return glm::dvec4(c * (1.0 - T) + bg * T, 1.0 - T);
}

struct SceneCase {
  Projection projection;
  bool rectilinear;
  bool placed;  // tilted() placement rather than the identity
};
std::string caseName(const ::testing::TestParamInfo<SceneCase>& info) {
  return std::string(info.param.projection == Projection::Perspective ? "Perspective" : "Orthographic") +
         (info.param.rectilinear ? "Rectilinear" : "Regular") + (info.param.placed ? "Placed" : "");
}
const SceneCase kSceneCases[] = {{Projection::Orthographic, false, false}, {Projection::Perspective, false, false},
                                 {Projection::Orthographic, true, false},  {Projection::Perspective, true, true},
                                 {Projection::Orthographic, false, true}};

class HomogeneousLattice : public ::testing::TestWithParam<SceneCase> {
 protected:
  Spec spec() const {
    Spec s = cubeSpec(GetParam().projection, 40);
    s.transfer_function.points = {point(0.0, c, tau)};
    return s;
  }
  Volume volume() const {
    return latticeVolume({5, 6, 4}, [](const glm::dvec3&) { return 0.5; }, GetParam().rectilinear,
                         GetParam().placed ? tilted() : glm::dmat4(1.0));
  }
  const glm::dvec3 c{0.9, 0.5, 0.2};
  const double tau = 0.8;
};

TEST_P(HomogeneousLattice, CellsMatchTheClosedForm) {
  VKVR_REQUIRE_RAYMARCHER();
  const Spec s = spec();
  const Volume v = volume();
  const auto r = march(s, {v});
  const auto [err, n] = worstPixel(r.image, s, v, [&](const Ray&, double t0, double t1, int, int) {
    return homogeneousPixel(c, std::exp(-tau * (t1 - t0)), s.background.color);
  });
  EXPECT_GT(n, 300);
  EXPECT_LE(err, 2e-5);
  EXPECT_GT(r.stats.cells, n);
}

// origin=entry (VTK): samples at t0 + m D, m = 1, 2, ... up to the exit, each
// a full step: T = exp(-tau D floor(L / D)).
TEST_P(HomogeneousLattice, EntryStepsCountAsVtksDo) {
  VKVR_REQUIRE_RAYMARCHER();
  const Spec s = spec();
  const Volume v = volume();
  const double D = 0.15;
  const auto r = march(s, {v}, approx({{"step", "0.15"}}));
  const auto nearInteger = [D](double L) { return std::fabs(L / D - std::round(L / D)) < 1e-3; };
  const auto [err, n] = worstPixel(
      r.image, s, v,
      [&](const Ray&, double t0, double t1, int, int) {
        return homogeneousPixel(c, std::exp(-tau * D * std::floor((t1 - t0) / D)), s.background.color);
      },
      [&](const Ray&, double t0, double t1, int, int) { return nearInteger(t1 - t0); });
  EXPECT_GT(n, 300);
  EXPECT_LE(err, 2e-5);
}

// origin=view_planes: samples on the planes of depth m D inside the volume,
// each a step of D / cos(angle to the view direction).
TEST_P(HomogeneousLattice, ViewPlaneStepsCountThePlanesCrossed) {
  VKVR_REQUIRE_RAYMARCHER();
  const Spec s = spec();
  const Volume v = volume();
  const Camera cam(s.view, s.image);
  const double D = 0.15;
  const auto r = march(s, {v}, approx({{"step", "0.15"}, {"origin", "view_planes"}}));
  const auto planes = [&](const Ray& ray, double t0, double t1) {
    const double cosine = glm::dot(ray.direction, -cam.w());
    return std::pair{std::floor(t1 * cosine / D) - std::ceil(t0 * cosine / D) + 1, D / cosine};
  };
  const auto onPlane = [&](const Ray& ray, double t0, double t1, int, int) {
    const double cosine = glm::dot(ray.direction, -cam.w());
    for (double z : {t0 * cosine / D, t1 * cosine / D})
      if (std::fabs(z - std::round(z)) < 1e-3) return true;
    return false;
  };
  const auto [err, n] = worstPixel(
      r.image, s, v,
      [&](const Ray& ray, double t0, double t1, int, int) {
        const auto [count, step] = planes(ray, t0, t1);
        return homogeneousPixel(c, std::exp(-tau * step * count), s.background.color);
      },
      onPlane);
  EXPECT_GT(n, 300);
  EXPECT_LE(err, 2e-5);
}

// jitter: the first sample at t0 + j D with j the pixel's tile entry.
TEST_P(HomogeneousLattice, JitteredStepsStartAtThePixelsOffset) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = spec();
  s.image.origin = ImageOrigin::BottomLeft;  // the tile is indexed by framebuffer rows, top down
  const Volume v = volume();
  const double D = 0.15;
  const int N = 8;
  const std::vector<float> tile = raymarch::jitterPattern(raymarch::Jitter::Blue, N);
  const auto r = march(s, {v}, approx({{"step", "0.15"}, {"jitter", "blue"}, {"jitter_tile", "8"}}));
  const auto offset = [&](int i, int j) {
    const int row = s.image.height - 1 - j;  // framebuffer row of stored row j
    return double(tile[size_t((row % N) * N + i % N)]);
  };
  const auto [err, n] = worstPixel(
      r.image, s, v,
      [&](const Ray&, double t0, double t1, int i, int j) {
        const double count = std::floor((t1 - t0) / D - offset(i, j)) + 1;
        return homogeneousPixel(c, std::exp(-tau * D * count), s.background.color);
      },
      [&](const Ray&, double t0, double t1, int i, int j) {
        const double x = (t1 - t0) / D - offset(i, j);
        return std::fabs(x - std::round(x)) < 1e-3;
      });
  EXPECT_GT(n, 300);
  EXPECT_LE(err, 2e-5);
}

// The opacity of a homogeneous step: alpha_u for the unit u = 1 / max tau
// (1 - e^{-tau u}, or min(tau u, 1)), corrected to 1 - (1 - alpha_u)^(D/u) or
// left; Williams-Max colour c alpha per step.
TEST_P(HomogeneousLattice, OpacityModelAndCorrectionAreTheirFormulas) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = spec();
  s.transfer_function.points = {point(0.0, c, tau), point(1.0, c, 2.5)};  // u = 1 / 2.5; the volume sits at 0.5
  const double tauHere = 0.5 * (tau + 2.5), u = 1 / 2.5, D = 0.15;
  const Volume v = volume();
  for (const char* opacity : {"exp", "linear"})
    for (const char* correction : {"on", "off"}) {
      const auto r = march(s, {v}, approx({{"step", "0.15"}, {"opacity", opacity}, {"correction", correction}}));
      const double unit = std::string(opacity) == "exp" ? 1 - std::exp(-tauHere * u) : std::min(tauHere * u, 1.0);
      const double alpha = std::string(correction) == "on" ? 1 - std::pow(1 - unit, D / u) : unit;
      const auto [err, n] = worstPixel(
          r.image, s, v,
          [&](const Ray&, double t0, double t1, int, int) {
            return homogeneousPixel(c, std::pow(1 - alpha, std::floor((t1 - t0) / D)), s.background.color);
          },
          [&](const Ray&, double t0, double t1, int, int) {
            const double x = (t1 - t0) / D;
            return std::fabs(x - std::round(x)) < 1e-3;
          });
      EXPECT_GT(n, 300);
      EXPECT_LE(err, 3e-5) << "opacity=" << opacity << " correction=" << correction;
    }
}

// early_termination=A: the march stops after the first sample that takes
// the opacity past A.
TEST_P(HomogeneousLattice, EarlyTerminationStopsPastTheThreshold) {
  VKVR_REQUIRE_RAYMARCHER();
  const Spec s = spec();
  const Volume v = volume();
  const double D = 0.15, A = 0.3, alpha = 1 - std::exp(-tau * D);
  const auto r = march(s, {v}, approx({{"step", "0.15"}, {"early_termination", "0.3"}}));
  const auto [err, n] = worstPixel(
      r.image, s, v,
      [&](const Ray&, double t0, double t1, int, int) {
        double count = std::floor((t1 - t0) / D), taken = 0, T = 1;
        while (taken < count && 1 - T <= A) T *= 1 - alpha, ++taken;
        return homogeneousPixel(c, T, s.background.color);
      },
      [&](const Ray&, double t0, double t1, int, int) {
        const double x = (t1 - t0) / D;
        return std::fabs(x - std::round(x)) < 1e-3;
      });
  EXPECT_GT(n, 300);
  EXPECT_LE(err, 2e-5);
  const auto full = march(s, {v}, approx({{"step", "0.15"}}));
  EXPECT_LT(r.stats.samples, full.stats.samples);
}
INSTANTIATE_TEST_SUITE_P(Scenes, HomogeneousLattice, ::testing::ValuesIn(kSceneCases), caseName);

// A field linear in world space is linear under trilinear interpolation of
// any placed lattice, so along each ray it is one linear piece between two
// transfer-function points: the exact answer is integratePiece's.
class LinearField : public ::testing::TestWithParam<SceneCase> {};

TEST_P(LinearField, CellsMatchTheSinglePieceClosedForm) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(GetParam().projection, 40);
  const auto field = [](const glm::dvec3& p) { return 0.5 + 0.2 * p.x - 0.15 * p.y + 0.1 * p.z; };
  s.transfer_function.points = {point(-1.0, {0.2, 0.4, 0.9}, 0.0), point(2.0, {1.0, 0.6, 0.1}, 3.0)};
  const Volume v = latticeVolume({6, 5, 7}, field, GetParam().rectilinear, GetParam().placed ? tilted() : glm::dmat4(1.0));
  const TransferFunction tf(s.transfer_function);
  for (const Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
    s.optical_model.glow = glow;
    const auto r = march(s, {v});
    const auto [err, n] = worstPixel(r.image, s, v, [&](const Ray& ray, double t0, double t1, int, int) {
      const TransferSample front = tf.evaluate(field(ray.origin + t0 * ray.direction)),
                           back = tf.evaluate(field(ray.origin + t1 * ray.direction));
      const PieceLight l = integratePiece({t1 - t0, front.extinction, back.extinction, front.color, back.color},
                                          OpticalModel::AbsorptionEmission, glow);
      return glm::dvec4(l.emitted + l.transmittance * s.background.color, 1.0 - l.transmittance);
    });
    EXPECT_GT(n, 300);
    EXPECT_LE(err, 2e-5) << "glow " << int(glow);
  }
}
INSTANTIATE_TEST_SUITE_P(Scenes, LinearField, ::testing::ValuesIn(kSceneCases), caseName);

// Every optical model and glow the renderers draw.
const std::vector<OpticalModelSpec> kEveryModel = {{OpticalModel::AbsorptionEmission, Glow::WilliamsMax},
                                                   {OpticalModel::AbsorptionEmission, Glow::WilhelmsVanGelder},
                                                   {OpticalModel::EmissionOnly, Glow::WilliamsMax},
                                                   {OpticalModel::EmissionOnly, Glow::WilhelmsVanGelder},
                                                   {OpticalModel::AbsorptionOnly, Glow::WilliamsMax}};

class TrilinearField : public ::testing::TestWithParam<SceneCase> {};

// step=cells against the brute-force march (independent of both the shader's
// and the exact integrator's piecewise integration), every model and glow.
void expectBruteForceMatch(const SceneCase& c) {
  Spec s = cubeSpec(c.projection, 20);
  bentTransfer(s);
  const Volume v = latticeVolume({5, 6, 5}, bentField, c.rectilinear, c.placed ? tilted() : glm::dmat4(1.0));
  for (const OpticalModelSpec& m : kEveryModel) {
    s.optical_model = m;
    const auto r = march(s, {v});
    const auto [err, n] = worstPixel(r.image, s, v, [&](const Ray& ray, double, double, int, int) {
      return test::referencePixel(v, s, ray, s.background.color, 40000);
    });
    EXPECT_GT(n, 80);
    EXPECT_LE(err, 1e-4) << "model " << int(m.model) << " glow " << int(m.glow);
    std::printf("trilinear field, model %d glow %d: max abs %.3g against the brute-force march\n", int(m.model),
                int(m.glow), err);
  }
}

// step=cells is the all-exact setting: it matches the CPU benchmark
// (renderExact) to 1e-4, every optical model and glow.
TEST_P(TrilinearField, CellsMatchTheExactIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  const SceneCase& c = GetParam();
  Spec s = cubeSpec(c.projection, 32);
  bentTransfer(s);
  const Volume v = latticeVolume({6, 7, 5}, bentField, c.rectilinear, c.placed ? tilted() : glm::dmat4(1.0));
  for (const OpticalModelSpec& m : kEveryModel) {
    s.optical_model = m;
    // Every pixel whose ray meets the lattice (emission only leaves alpha 0).
    const ImageRGBA exact = renderExact(s, {v}, ExactOptions{});
    const auto [err, n] = worstPixel(march(s, {v}).image, s, v, [&](const Ray&, double, double, int i, int j) {
      const float* p = exact.at(i, j);
      return glm::dvec4(p[0], p[1], p[2], p[3]);
    });
    EXPECT_GT(n, 200);
    EXPECT_LE(err, 1e-4) << "model " << int(m.model) << " glow " << int(m.glow);
    std::printf("trilinear field, model %d glow %d: max abs %.3g over %d pixels against renderExact\n", int(m.model),
                int(m.glow), err, n);
  }
}

// The real data: ironProt (68^3, unsigned char) under the transfer function of
// VTK's test and neghip (66^3 SLC, unsigned char), orthographic and
// perspective, against renderExact.
TEST(RaymarchRenderer, CellsMatchTheExactIntegratorOnRealData) {
  VKVR_REQUIRE_RAYMARCHER();
  if (!std::filesystem::exists(std::filesystem::path(VKVR_SHARED_DATA) / "ironprot_pt_reference/ironProt.vtk"))
    GTEST_SKIP() << "no ../shared/data/ironprot_pt_reference";
  for (const char* name : {"ironprot.json", "neghip.json"}) {
    Spec s = loadSpec(std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / name);
    s.image.width = s.image.height = 48;
    const std::vector<Volume> vols = loadVolumes(s);
    for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
      Spec v = s;
      if (projection == Projection::Orthographic) {
        v.view.projection = Projection::Orthographic;
        v.view.left = v.view.bottom = -48, v.view.right = v.view.top = 48;
      }
      const auto d = difference(march(v, vols).image, renderExact(v, vols, ExactOptions{}));
      const char* how = projection == Projection::Perspective ? "perspective" : "orthographic";
      EXPECT_GT(d.pixels, 300) << name << " " << how;  // of 48^2: the protein covers a sixth or more
      EXPECT_LE(d.maxAbs, 1e-4) << name << " " << how;
      std::printf("%s %s 48^2: max abs %.3g, mean %.3g over %lld pixels against renderExact\n", name, how, d.maxAbs,
                  d.meanAbs, (long long)d.pixels);
    }
  }
}

// Fixed steps skip bricks where the table is zero: on the real data (most of
// both lattices maps to nothing) every fixed-step setting gives the same
// image, to the bit, and counts the same samples as a march that fetches
// every one.
TEST(RaymarchRenderer, SkippingEmptySpaceChangesNoImage) {
  VKVR_REQUIRE_RAYMARCHER();
  if (!std::filesystem::exists(std::filesystem::path(VKVR_SHARED_DATA) / "ironprot_pt_reference/ironProt.vtk"))
    GTEST_SKIP() << "no ../shared/data/ironprot_pt_reference";
  raymarch::RaymarchRenderer fetchingAll;
  fetchingAll.setSkipEmptySpace(false);
  const std::vector<std::map<std::string, std::string>> settings = {
      {{"step", "0.5vox"}},
      {{"step", "1vox"}, {"origin", "view_planes"}},
      {{"step", "1vox"}, {"jitter", "blue"}},
      {{"step", "0.5vox"}, {"filter", "nearest"}},
      {{"step", "0.5vox"}, {"filter", "hardware"}},
      {{"step", "0.5vox"}, {"volume", "r8"}, {"opacity", "linear"}},
      {{"step", "0.5vox"}, {"volume", "r16"}, {"tf_table", "64"}, {"correction", "off"}},
      {{"step", "0.5vox"}, {"early_termination", "0.9"}},
      {{"preset", "vtk_gpu"}}};
  for (const char* name : {"ironprot.json", "neghip.json"}) {
    Spec s = loadSpec(std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / name);
    s.image.width = s.image.height = 40;
    const std::vector<Volume> vols = loadVolumes(s);
    for (const auto& kv : settings) {
      const auto skipping = march(s, vols, approx(kv)), fetching = fetchingAll.render(s, vols, approx(kv));
      EXPECT_GT(skipping.stats.samplesSkipped, skipping.stats.samples / 10) << name << " " << kv.begin()->second;
      EXPECT_EQ(fetching.stats.samplesSkipped, 0);
      EXPECT_EQ(skipping.stats.samples, fetching.stats.samples) << name;
      EXPECT_EQ(skipping.image.rgba, fetching.image.rgba) << name << " " << kv.size() << " keys from " << kv.begin()->first;
    }
  }
}

TEST(RaymarchRenderer, CellsMatchABruteForceMarchInEveryOpticalModel) {
  VKVR_REQUIRE_RAYMARCHER();
  expectBruteForceMatch({Projection::Perspective, true, true});
}

INSTANTIATE_TEST_SUITE_P(Scenes, TrilinearField, ::testing::ValuesIn(kSceneCases), caseName);

// The eye inside the lattice: the march starts at the near plane.
TEST(RaymarchRenderer, EyeInsideTheVolume) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(Projection::Perspective, 24, 0.5);
  s.view.left = s.view.bottom = -1.2, s.view.right = s.view.top = 1.2, s.view.near = 0.05;
  bentTransfer(s);
  const Volume v = latticeVolume({5, 6, 5}, bentField);
  const auto r = march(s, {v});
  const auto [err, n] = worstPixel(r.image, s, v, [&](const Ray& ray, double, double, int, int) {
    return test::referencePixel(v, s, ray, s.background.color, 40000);
  });
  EXPECT_EQ(n, 24 * 24);
  EXPECT_LE(err, 1e-4);
}

// --- each approximation's direction --------------------------------------

struct Errors {
  double max = 0, rms = 0;
};
Errors against(const ImageRGBA& a, const ImageRGBA& b) {
  Errors e;
  double sum = 0;
  int64_t n = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    const double d = std::fabs(double(a.rgba[i]) - b.rgba[i]);
    e.max = std::max(e.max, d);
    sum += d * d;
    ++n;
  }
  e.rms = std::sqrt(sum / double(n));
  return e;
}

class Approximations : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::raymarcher()) GTEST_SKIP() << "no Vulkan device (install mesa-vulkan-drivers)";
    spec = cubeSpec(Projection::Orthographic, 48);
    bentTransfer(spec);
    volume = latticeVolume({9, 9, 9}, bentField);
    exact = march(spec, {volume}).image;
  }
  Errors error(const std::map<std::string, std::string>& kv) { return against(march(spec, {volume}, approx(kv)).image, exact); }
  Spec spec;
  Volume volume;
  ImageRGBA exact;
};

TEST_F(Approximations, SmallerStepsConverge) {
  const Errors coarse = error({{"step", "1vox"}}), fine = error({{"step", "0.25vox"}}), finer = error({{"step", "0.0625vox"}});
  std::printf("step 1, 1/4, 1/16 vox: rms %.3g %.3g %.3g\n", coarse.rms, fine.rms, finer.rms);
  EXPECT_LT(fine.rms, 0.5 * coarse.rms);
  EXPECT_LT(finer.rms, 0.5 * fine.rms);
  EXPECT_GT(coarse.max, 1e-3);
}

TEST_F(Approximations, TrapezoidAndPreintegrationBeatRiemann) {
  const Errors riemann = error({{"step", "0.5vox"}}), trapezoid = error({{"step", "0.5vox"}, {"integration", "trapezoid"}}),
               preint = error({{"step", "0.5vox"}, {"integration", "preint:512"}});
  std::printf("step 0.5 vox: riemann rms %.3g, trapezoid %.3g, preint:512 %.3g\n", riemann.rms, trapezoid.rms, preint.rms);
  EXPECT_LT(trapezoid.rms, riemann.rms);
  EXPECT_LT(preint.rms, trapezoid.rms);
}

TEST_F(Approximations, JitterTradesStructureForSmallerNoise) {
  const Errors none = error({{"step", "1vox"}}), blue = error({{"step", "1vox"}, {"jitter", "blue"}}),
               white = error({{"step", "1vox"}, {"jitter", "white"}});
  std::printf("step 1 vox: rms none %.3g, blue %.3g, white %.3g\n", none.rms, blue.rms, white.rms);
  EXPECT_LT(blue.rms, none.rms);
  EXPECT_GT(blue.max, 0.0);
}

TEST_F(Approximations, NearestSamplesMakeStaircases) {
  const Errors trilinear = error({{"step", "0.0625vox"}}), nearest = error({{"step", "0.0625vox"}, {"filter", "nearest"}});
  std::printf("step 1/16 vox: rms trilinear %.3g, nearest %.3g\n", trilinear.rms, nearest.rms);
  EXPECT_GT(nearest.rms, 5 * trilinear.rms);
}

// The sampler's linear filter weighs the texels with subTexelPrecisionBits
// (8 on lavapipe; lavapipe filters float and 16-bit images with float
// weights, 8-bit ones with 8-bit weights): close to the float interpolation
// of the same texels, and not equal to it where the weights are quantised.
// Emission only with the glow equal to the scalar, so that a pixel is the
// integral of s along the ray and differs by at most L max |ds|.
TEST_F(Approximations, HardwareFilterWeightsAreQuantised) {
  spec.optical_model = {OpticalModel::EmissionOnly, Glow::WilhelmsVanGelder};
  spec.transfer_function.points = {point(-1.0, glm::dvec3(-1.0), 0.0), point(2.0, glm::dvec3(2.0), 0.0)};
  const int bits = int(test::raymarcher()->context().limits().subTexelPrecisionBits);
  double lo = 1e300, hi = -1e300;
  for (double v : volume.scalar) lo = std::min(lo, v), hi = std::max(hi, v);
  // Each weight off by at most 2^-(bits+1): |ds| <= 3 2^-(bits+1) (hi - lo),
  // over a ray of at most the cube's diagonal.
  const double bound = 2 * std::sqrt(3.0) * 3 * std::ldexp(1.0, -(bits + 1)) * (hi - lo);
  for (const char* format : {"r32f", "r8"}) {
    const auto a = approx({{"step", "0.0625vox"}, {"volume", format}});
    const auto b = approx({{"step", "0.0625vox"}, {"volume", format}, {"filter", "hardware"}});
    const Errors e = against(march(spec, {volume}, a).image, march(spec, {volume}, b).image);
    std::printf("volume=%s: hardware against trilinear filter (%d-bit weights): max %.3g (bound %.3g), rms %.3g\n", format,
                bits, e.max, bound, e.rms);
    EXPECT_LT(e.max, bound) << format;
    if (std::string(format) == "r8") {
      EXPECT_GT(e.max, 1e-5) << "8-bit images filtered without quantised weights";
    }
  }
}

TEST_F(Approximations, StoragePrecisionOrdersTheError) {
  const Errors r16 = error({{"volume", "r16"}}), r8 = error({{"volume", "r8"}});
  std::printf("step=cells: rms r16 %.3g, r8 %.3g\n", r16.rms, r8.rms);
  EXPECT_LT(r16.rms, 1e-4);
  EXPECT_GT(r8.rms, 10 * r16.rms);
}

TEST_F(Approximations, CoarseTablesMissNarrowPeaks) {
  // A spike 0.01 wide at s = 0.6: a 16-entry table over the data's range misses it.
  spec.transfer_function.points = {point(0.0, {0.2, 0.2, 0.8}, 0.3), point(0.595, {0.2, 0.2, 0.8}, 0.3),
                                   point(0.6, {1.0, 0.9, 0.1}, 20.0), point(0.605, {0.2, 0.2, 0.8}, 0.3),
                                   point(1.0, {0.2, 0.2, 0.8}, 0.3)};
  exact = march(spec, {volume}).image;
  const Errors coarse = error({{"tf_table", "16"}}), fine = error({{"tf_table", "8192"}});
  std::printf("narrow peak: rms tf_table=16 %.3g, 8192 %.3g\n", coarse.rms, fine.rms);
  EXPECT_GT(coarse.rms, 10 * fine.rms);
}

bool deviceCutsLoops() { return test::raymarcher()->deviceName().find("llvmpipe") != std::string::npos; }

// llvmpipe ends all loops of a shader invocation once their iterations reach
// 65535 in total (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), and step=cells
// spends several on every table point a ray crosses: on this scene the rays
// of tf_table=16384 came out short there (rms 0.035, max 1.55) until the
// shader checked. Every size converges to the exact table or, where the
// device cuts the loops, is refused naming the limit; never a wrong image.
TEST_F(Approximations, VeryFineTablesConvergeToTheExactTableOrAreRefused) {
  spec.transfer_function.points = {point(0.0, {0.2, 0.2, 0.8}, 0.3), point(0.595, {0.2, 0.2, 0.8}, 0.3),
                                   point(0.6, {1.0, 0.9, 0.1}, 20.0), point(0.605, {0.2, 0.2, 0.8}, 0.3),
                                   point(1.0, {0.2, 0.2, 0.8}, 0.3)};
  exact = march(spec, {volume}).image;
  int refused = 0;
  for (const char* n : {"4096", "8192", "16384", "32768"}) {
    try {
      const Errors e = error({{"tf_table", n}});
      std::printf("tf_table=%s: rms %.3g, max %.3g\n", n, e.rms, e.max);
      EXPECT_LT(e.max, 1e-3) << "tf_table=" << n;
    } catch (const InputError& err) {
      std::printf("tf_table=%s: refused\n", n);
      ++refused;
      EXPECT_TRUE(deviceCutsLoops()) << err.what();
      EXPECT_EQ(err.where(), "/renderer/approximations");
      EXPECT_NE(std::string(err.what()).find("LP_MAX_TGSI_LOOP_ITERATIONS"), std::string::npos) << err.what();
      EXPECT_NE(std::string(err.what()).find("coarser tf_table"), std::string::npos) << err.what();
    }
  }
  // 4096 and 8192 fit llvmpipe's budget; 32768 (about 2^15 points, each
  // crossed by many rays) cannot.
  if (deviceCutsLoops()) {
    EXPECT_GE(refused, 1);
  }
  EXPECT_LE(refused, 2);
}

TEST(RaymarchRenderer, StagedFramebufferGivesTheSameImage) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(Projection::Orthographic, 37);
  s.image.height = 23;
  s.background.type = BackgroundType::Checkerboard;
  s.background.square_size = 5;
  bentTransfer(s);
  const Volume v = latticeVolume({5, 6, 5}, bentField);
  raymarch::RaymarchRenderer staged("", gpu::FramebufferAccess::Staged);
  for (const char* step : {"cells", "0.5vox"}) {
    const ImageRGBA a = march(s, {v}, approx({{"step", step}})).image, b = staged.render(s, {v}, approx({{"step", step}})).image;
    EXPECT_EQ(a.rgba, b.rgba) << step;
  }
}

TEST(RaymarchRenderer, KeepsTheVolumeImageWhileTheDataAreTheSame) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(Projection::Orthographic, 16);
  bentTransfer(s);
  Volume v = latticeVolume({5, 6, 5}, bentField);
  raymarch::RaymarchRenderer r;
  EXPECT_TRUE(r.render(s, {v}, {}).stats.volumeUploaded);
  EXPECT_FALSE(r.render(s, {v}, {}).stats.volumeUploaded);
  EXPECT_TRUE(r.render(s, {v}, approx({{"volume", "r8"}})).stats.volumeUploaded);
  const ImageRGBA before = r.render(s, {v}, {}).image;
  v.scalar[17] += 0.25;
  const auto after = r.render(s, {v}, {});
  EXPECT_TRUE(after.stats.volumeUploaded);
  EXPECT_NE(after.image.rgba, before.rgba);
}

// --- what the renderer refuses --------------------------------------------

void expectRefusal(const Spec& s, const std::vector<Volume>& vols, const std::string& where, const std::string& words,
                   const raymarch::Approximations& a = {}) {
  try {
    test::raymarcher()->render(s, vols, a);
    FAIL() << "no error; expected one at " << where;
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), where) << e.what();
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

// A fixed-step march longer than llvmpipe's 65535 loop iterations per
// invocation (see VeryFineTablesConvergeToTheExactTableOrAreRefused) is
// refused there, naming the limit; another device renders it.
TEST(RaymarchRenderer, RefusesMarchesTheDeviceWouldCutShort) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(Projection::Orthographic, 6);
  bentTransfer(s);
  const Volume v = latticeVolume({9, 9, 9}, bentField);
  const raymarch::Approximations a = approx({{"step", "0.0001vox"}});  // about 80000 samples per ray
  if (deviceCutsLoops()) {
    expectRefusal(s, {v}, "/renderer/approximations", "LP_MAX_TGSI_LOOP_ITERATIONS", a);
    EXPECT_EQ(march(s, {v}, approx({{"step", "0.001vox"}})).image.rgba.size(), size_t(6 * 6 * 4));  // 8000 fit
  } else {
    EXPECT_GT(march(s, {v}, a).stats.samples, 65535);
  }
}

TEST(RaymarchRenderer, RefusesWhatItCannotDraw) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = cubeSpec(Projection::Orthographic, 16);
  bentTransfer(s);
  const Volume v = latticeVolume({5, 6, 5}, bentField);
  expectRefusal(s, {v, v}, "/dataset/grids", "one lattice");
  expectRefusal(s, {test::cubeVolume(2, bentField)}, "/dataset/grids/0/interpolation", "tetrahedral mesh");
  Volume cells = v;
  cells.location = FieldLocation::Cell;
  expectRefusal(s, {cells}, "/dataset/grids/0/location", "cell field");
  Spec spp = s;
  spp.image.samples_per_pixel = 2;
  expectRefusal(spp, {v}, "/image/samples_per_pixel", "one ray per pixel");
  Spec noTf = s;
  noTf.transfer_function.points.clear();
  expectRefusal(noTf, {v}, "/transfer_function/points", "at least one point");
  Spec linear = s;
  linear.dataset.grids.push_back(GridSpec{});
  expectRefusal(linear, {v}, "/dataset/grids/0/interpolation", "trilinear");
  expectRefusal(s, {v}, "/renderer/approximations/step", "at most 1e6", approx({{"step", "1e-7"}}));
}

}  // namespace
}  // namespace vkvr
