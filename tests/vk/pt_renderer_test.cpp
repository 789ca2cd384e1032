// The projected-tetrahedra renderer against independently known images: the
// closed form of a homogeneous cube (ray-box lengths), the exact CPU
// integrator (renderer/exact) on convex meshes, and the expected direction
// and size of every approximation's change.
#include <cmath>
#include <cstdio>
#include <tuple>

#include <gtest/gtest.h>

#include "camera/camera.h"
#include "exact/exact_integrator.h"
#include "pt_test_scenes.h"
#include "util/error.h"
#include "vk/pt/approximations.h"

namespace vkvr {
namespace {

using test::cubeSpec;
using test::cubeVolume;
using test::difference;
using test::point;

pt::Approximations approx(const std::map<std::string, std::string>& kv) { return pt::parseApproximations(kv); }

ImageRGBA renderPt(const Spec& spec, const std::vector<Volume>& vols, const pt::Approximations& a = {}) {
  return test::renderer()->render(spec, vols, a).image;
}

// Length of a ray inside the box [-h, h]^3 (slab method), clipped to [tMin, tMax].
double boxLength(const Ray& r, double h) {
  double t0 = r.tMin, t1 = r.tMax;
  for (int k = 0; k < 3; ++k) {
    if (r.direction[k] == 0) {
      if (std::fabs(r.origin[k]) > h) return 0;
      continue;
    }
    double a = (-h - r.origin[k]) / r.direction[k], b = (h - r.origin[k]) / r.direction[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return std::max(0.0, t1 - t0);
}

// Seen down the z axis, the cells' diagonal faces are parallel to the rays
// through whole rows of pixel centres: each such ray lies in a face that two
// tets share, and must be counted once (pt.frag's tie rule).
class HomogeneousCube : public ::testing::TestWithParam<std::tuple<Projection, bool>> {};

TEST_P(HomogeneousCube, MatchesClosedForm) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(std::get<0>(GetParam()), 64);
  if (std::get<1>(GetParam())) spec.view.eye = {0.0, 0.0, 5.0};
  const glm::dvec3 c(0.9, 0.5, 0.2);
  const double tau = 0.8;
  spec.transfer_function.points = {point(0.0, c, tau)};
  const std::vector<Volume> vols = {cubeVolume(3, [](const glm::dvec3&) { return 0.5; })};
  const ImageRGBA img = renderPt(spec, vols);
  const Camera cam(spec.view, spec.image);
  double maxErr = 0;
  int inside = 0, worstI = 0, worstJ = 0;
  double worstL = 0;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 64; ++i) {
      const glm::dvec2 s = cam.samplePosition(i, j);
      const double L = boxLength(cam.rayThrough(s.x, s.y), 1.0);
      const double T = std::exp(-tau * L);
      const float* p = img.at(i, j);
      double e = std::fabs(p[3] - (1 - T));
      for (int k = 0; k < 3; ++k) e = std::max(e, std::fabs(p[k] - (c[k] * (1 - T) + spec.background.color[k] * T)));
      if (e > maxErr) maxErr = e, worstI = i, worstJ = j, worstL = L;
      inside += L > 0;
    }
  EXPECT_GT(inside, 1000);
  EXPECT_LE(maxErr, 2e-5) << "at pixel " << worstI << "," << worstJ << " where L = " << worstL;
}
INSTANTIATE_TEST_SUITE_P(Projections, HomogeneousCube,
                         ::testing::Combine(::testing::Values(Projection::Orthographic, Projection::Perspective),
                                            ::testing::Bool()));

// test::bendingField on a cube of n^3 cells (with test::bendingTransfer).
std::vector<Volume> bendingScene(int n = 4) { return {cubeVolume(n, test::bendingField)}; }
using test::bendingTransfer;

struct ExactCase {
  Projection projection;
  double distance;  // 0.5: the eye inside the cube, cells cross the near plane
  bool downTheAxis = false;  // seen along z: faces parallel to the rays
};
class MatchesExact : public ::testing::TestWithParam<ExactCase> {};

Spec exactCaseSpec(const ExactCase& c) {
  Spec spec = cubeSpec(c.projection, 48, c.distance);
  if (c.distance < 1) spec.view.left = spec.view.bottom = -1.2, spec.view.right = spec.view.top = 1.2, spec.view.near = 0.05;
  if (c.downTheAxis) spec.view.eye = {0.0, 0.0, c.distance};
  bendingTransfer(spec);
  return spec;
}

TEST_P(MatchesExact, AllExactSettingsAgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = exactCaseSpec(GetParam());
  const auto vols = bendingScene();
  const pt::PtResult pt = test::renderer()->render(spec, vols, {});
  const ImageRGBA exact = renderExact(spec, vols, ExactOptions{});
  const auto d = difference(pt.image, exact);
  EXPECT_GT(d.pixels, 800);
  EXPECT_LE(d.maxAbs, 1e-4) << "mean " << d.meanAbs;
  // Both pipelines drew: thin tets with at most one breakpoint went to the
  // simple-tet one, optically thick, two-breakpoint (and near-plane) ones to the other.
  EXPECT_GT(pt.stats.simpleTets, 0);
  EXPECT_LT(pt.stats.simpleTets, pt.stats.tets - pt.stats.culledTets);
  std::printf("pt vs exact: max abs %.3g, mean abs %.3g over %lld non-background pixels; %lld of %lld tets simple\n",
              d.maxAbs, d.meanAbs, (long long)d.pixels, (long long)pt.stats.simpleTets, (long long)pt.stats.tets);
}

// The framebuffer reached in place (a linear image, where the device blends
// into one) and through a buffer and copies give the same picture, for every
// framebuffer format, with a checkerboard background that the copies must
// keep in place.
TEST(PtRenderer, FramebufferInPlaceAndStagedAgree) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Perspective, 37);  // odd width: no row padding hides a pitch error
  spec.image.height = 29;
  spec.background.type = BackgroundType::Checkerboard;
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  pt::PtRenderer staged("", pt::FramebufferAccess::Staged);
  for (const char* fb : {"rgba32f", "rgba16f", "rgba8"}) {
    const auto a = approx({{"framebuffer", fb}});
    const auto d = difference(renderPt(spec, vols, a), staged.render(spec, vols, a).image);
    EXPECT_GT(d.pixels, 200) << fb;
    EXPECT_EQ(d.maxAbs, 0.0) << fb;
  }
}

// A mesh far finer than the image: many tets hold no pixel's sample point and
// are not drawn, and the picture is still the exact integrator's. Its tets are
// thin, so most go to the simple-tet pipeline, many across a breakpoint (one
// of them the discontinuity at 0.55).
TEST(PtRenderer, TetsWithoutASamplePointAreSkippedWithoutLosingLight) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Perspective, 12);
  bendingTransfer(spec);
  const auto vols = bendingScene(20);  // cells of a third of a pixel
  const pt::PtResult pt = test::renderer()->render(spec, vols, {});
  EXPECT_GT(pt.stats.culledTets, pt.stats.tets / 4);
  EXPECT_GT(pt.stats.simpleTets, (pt.stats.tets - pt.stats.culledTets) / 2);
  std::printf("%lld of %lld tets hold no sample point\n", (long long)pt.stats.culledTets, (long long)pt.stats.tets);
  const auto d = difference(pt.image, renderExact(spec, vols, ExactOptions{}));
  EXPECT_GT(d.pixels, 60);
  EXPECT_LE(d.maxAbs, 1e-4) << "mean " << d.meanAbs;
}
// Wilhelms-Van Gelder glow (g = colour) with absorption and emission: the
// GLSL moments (optics.glsl powerMoments) in the full pipeline.
TEST_P(MatchesExact, WilhelmsVanGelderGlowAgreesWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = exactCaseSpec(GetParam());
  spec.optical_model.glow = Glow::WilhelmsVanGelder;
  const auto vols = bendingScene();
  const auto d = difference(renderPt(spec, vols), renderExact(spec, vols, ExactOptions{}));
  EXPECT_GT(d.pixels, 800);
  EXPECT_LE(d.maxAbs, 1e-4) << "mean " << d.meanAbs;
  std::printf("pt vs exact, wilhelms_van_gelder: max abs %.3g, mean abs %.3g over %lld non-background pixels\n",
              d.maxAbs, d.meanAbs, (long long)d.pixels);
}
INSTANTIATE_TEST_SUITE_P(Views, MatchesExact,
                         ::testing::Values(ExactCase{Projection::Orthographic, 5.0}, ExactCase{Projection::Perspective, 5.0},
                                           ExactCase{Projection::Perspective, 0.5}, ExactCase{Projection::Orthographic, 0.5},
                                           ExactCase{Projection::Orthographic, 5.0, true},
                                           ExactCase{Projection::Perspective, 5.0, true}));

// Optically thick tets (longest edge x largest tau from 2 to 3.8) go to the
// simple-tet pipeline, whose fragments cut each segment into up to four equal
// parts no deeper than 1 (tet_project.comp's partsOf), crossing the breakpoint
// at 0.5 on the way; with tau doubled, the tets deeper than that go to the
// other pipeline. Both images are the CPU integrator's.
class ThickTets : public ::testing::TestWithParam<Projection> {};
TEST_P(ThickTets, AreIntegratedInPartsAndMatchTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  for (const double scale : {1.0, 2.0}) {
    Spec spec = cubeSpec(GetParam(), 48);
    spec.transfer_function.points = {point(0.0, {0.0, 0.0, 0.0}, 0.0), point(0.5, {0.5, 0.2, 0.9}, 1.15 * scale),
                                     point(1.0, {1.0, 1.0, 1.0}, 2.3 * scale)};
    const std::vector<Volume> vols = {cubeVolume(2, [](const glm::dvec3& p) { return 0.5 + 0.45 * p.z; })};
    const pt::PtResult pt = test::renderer()->render(spec, vols, {});
    const int64_t drawn = pt.stats.tets - pt.stats.culledTets;
    if (scale == 1.0) EXPECT_EQ(pt.stats.simpleTets, drawn);
    else EXPECT_LT(pt.stats.simpleTets, drawn);
    const auto d = difference(pt.image, renderExact(spec, vols, ExactOptions{}));
    EXPECT_GT(d.pixels, 800);
    EXPECT_LE(d.maxAbs, 1e-4) << "tau x" << scale << ", mean " << d.meanAbs;
    std::printf("thick tets, tau x%g: %lld of %lld drawn tets simple; pt vs exact max abs %.3g, mean abs %.3g\n", scale,
                (long long)pt.stats.simpleTets, (long long)drawn, d.maxAbs, d.meanAbs);
  }
}
INSTANTIATE_TEST_SUITE_P(Projections, ThickTets, ::testing::Values(Projection::Orthographic, Projection::Perspective));

// A ten-point table over a field that spans several of its points in most
// tets: those go to the general pipeline, the rest to the simple-tet one,
// scattered through the visibility order. The draws group tets that share no
// tile (DrawGroups in vk/pt/pt_renderer.cpp), fewer than half the runs of one
// pipeline in that order, and the image is still the CPU integrator's.
class ManyBreakpoints : public ::testing::TestWithParam<Projection> {};
TEST_P(ManyBreakpoints, GroupedDrawsKeepEveryPixelsOrder) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(GetParam(), 128);
  const glm::dvec3 colours[3] = {{0.9, 0.2, 0.1}, {0.1, 0.8, 0.3}, {0.2, 0.3, 1.0}};
  for (int i = 0; i < 9; ++i)
    spec.transfer_function.points.push_back(point(0.1 + 0.09 * i, colours[i % 3], i % 2 ? 2.2 : 0.3));
  spec.transfer_function.points.insert(spec.transfer_function.points.begin() + 5, point(0.46, {1.0, 1.0, 0.2}, 1.4));
  const std::vector<Volume> vols = {cubeVolume(5, [](const glm::dvec3& p) {
    return 0.5 + 0.35 * std::sin(1.4 * p.x - 0.8 * p.y) * std::cos(0.7 * p.z);
  })};
  const pt::PtResult pt = test::renderer()->render(spec, vols, {});
  const int64_t drawn = pt.stats.tets - pt.stats.culledTets, general = drawn - pt.stats.simpleTets;
  EXPECT_GT(pt.stats.simpleTets, drawn / 4);
  EXPECT_GT(general, drawn / 4);
  EXPECT_LT(pt.stats.draws, pt.stats.pipelineRuns / 2);
  const auto d = difference(pt.image, renderExact(spec, vols, ExactOptions{}));
  EXPECT_GT(d.pixels, 6000);
  EXPECT_LE(d.maxAbs, 1e-4) << "mean " << d.meanAbs;
  std::printf("%lld drawn tets, %lld general, %lld runs of one pipeline in %lld draws; pt vs exact max abs %.3g, mean abs "
              "%.3g\n", (long long)drawn, (long long)general, (long long)pt.stats.pipelineRuns, (long long)pt.stats.draws,
              d.maxAbs, d.meanAbs);
}
INSTANTIATE_TEST_SUITE_P(Projections, ManyBreakpoints, ::testing::Values(Projection::Orthographic, Projection::Perspective));

TEST(PtApproximations, Rgba8IsBoundedByTheEightBitStepPerComposite) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 48);
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  const auto d = difference(renderPt(spec, vols, approx({{"framebuffer", "rgba8"}})), renderPt(spec, vols));
  // A ray crosses at most 3 cells per axis of the 3^3 grid times 6 tets' worth
  // of faces; bound it by the cells a diagonal ray can meet (3 * 3 * 6 = 54)
  // plus the background write: each composite rounds by at most half a step.
  EXPECT_GT(d.maxAbs, 0.5 / 255);
  EXPECT_LE(d.maxAbs, 55 * 0.5 / 255);
}

TEST(PtApproximations, Rgba16fIsCloseButNotExact) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 48);
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  const auto d = difference(renderPt(spec, vols, approx({{"framebuffer", "rgba16f"}})), renderPt(spec, vols));
  EXPECT_GT(d.maxAbs, 1e-5);
  EXPECT_LE(d.maxAbs, 55 * std::ldexp(1.0, -11));  // half a half-float ulp at 1 per composite
}

TEST(PtApproximations, SortNoneOnAShuffledMeshIsFarOff) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 48);
  bendingTransfer(spec);
  const std::vector<Volume> vols = {test::shuffled(bendingScene(4)[0], 7)};
  const auto sorted = renderPt(spec, vols);
  const auto unsorted = difference(renderPt(spec, vols, approx({{"sort", "none"}})), sorted);
  const auto centroid = difference(renderPt(spec, vols, approx({{"sort", "centroid"}})), sorted);
  EXPECT_GT(unsorted.maxAbs, 0.1);
  EXPECT_GT(unsorted.meanAbs, 0.01);
  // Centroid order is exact-or-nearly on this regular grid: much closer than no order.
  EXPECT_LT(centroid.meanAbs, 0.1 * unsorted.meanAbs);
}

TEST(PtApproximations, PsiTableErrorShrinksWithItsSize) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 48);
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  const auto exact = renderPt(spec, vols);
  const auto coarse = difference(renderPt(spec, vols, approx({{"integration", "psi:8"}})), exact);
  const auto fine = difference(renderPt(spec, vols, approx({{"integration", "psi:512"}})), exact);
  EXPECT_GT(coarse.maxAbs, 4 * fine.maxAbs);
  EXPECT_LE(fine.maxAbs, 1e-3);  // Moreland: table error seldom above 1e-3
}

// preint:N looks the whole segment up in an N^3 table of exact segment
// integrals: its error against the exact image is the table's interpolation
// error. With a continuous transfer function it shrinks everywhere as N grows
// (O(h) where a segment end crosses a breakpoint, the entries' kinks); with a
// discontinuity the segments whose ends both lie near it stay wrong at any N
// (their entries jump across s_f = s_b), so there only the mean shrinks.
TEST(PtApproximations, PreintegrationConvergesToTheExactImage) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Perspective, 48);
  const auto vols = bendingScene(3);
  for (Glow glow : {Glow::WilliamsMax, Glow::WilhelmsVanGelder}) {
    spec.optical_model.glow = glow;
    spec.transfer_function.points = {point(0.2, {0.1, 0.2, 0.9}, 0.2), point(0.45, {0.9, 0.3, 0.1}, 2.5),
                                     point(0.55, {0.2, 0.9, 0.3}, 0.4), point(0.8, {0.5, 0.1, 0.6}, 3.0)};
    const ImageRGBA exact = renderExact(spec, vols, ExactOptions{});
    test::Difference d[3];
    const int sizes[3] = {8, 64, 128};
    for (int i = 0; i < 3; ++i) {
      d[i] = difference(renderPt(spec, vols, approx({{"integration", "preint:" + std::to_string(sizes[i])}})), exact);
      std::printf("glow %d, continuous TF, preint:%d vs exact: max abs %.3g, mean abs %.3g\n", int(glow), sizes[i],
                  d[i].maxAbs, d[i].meanAbs);
    }
    // Measured (lavapipe): max 0.155 / 9.3e-3 / 2.3e-3 (williams_max) and
    // 0.108 / 0.0175 / 4.5e-3 (wilhelms_van_gelder) at N = 8 / 64 / 128.
    EXPECT_LT(d[1].maxAbs, d[0].maxAbs / 4) << "glow " << int(glow);
    EXPECT_LT(d[2].maxAbs, d[1].maxAbs / 2) << "glow " << int(glow);
    EXPECT_LE(d[2].maxAbs, 7e-3) << "glow " << int(glow);
    EXPECT_LE(d[2].meanAbs, 1e-4) << "glow " << int(glow);

    bendingTransfer(spec);  // with a discontinuity at 0.55
    const ImageRGBA exactBending = renderExact(spec, vols, ExactOptions{});
    const auto coarse = difference(renderPt(spec, vols, approx({{"integration", "preint:8"}})), exactBending);
    const auto fine = difference(renderPt(spec, vols, approx({{"integration", "preint:64"}})), exactBending);
    std::printf("glow %d, discontinuous TF: preint:8 mean abs %.3g (max %.3g), preint:64 mean abs %.3g (max %.3g)\n",
                int(glow), coarse.meanAbs, coarse.maxAbs, fine.meanAbs, fine.maxAbs);
    EXPECT_LT(fine.meanAbs, coarse.meanAbs / 8) << "glow " << int(glow);
  }
}

TEST(PtApproximations, ScreenInterpolationIsExactInOrthographicAndNotInPerspective) {
  VKVR_REQUIRE_VULKAN();
  for (Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = cubeSpec(p, 48, 2.5);
    bendingTransfer(spec);
    const auto vols = bendingScene(3);
    const auto d = difference(renderPt(spec, vols, approx({{"interp", "screen"}})), renderPt(spec, vols));
    if (p == Projection::Orthographic) EXPECT_LE(d.maxAbs, 2e-4);
    else EXPECT_GT(d.maxAbs, 5e-3);
  }
}

// Pre-classification interpolates colour and extinction, post the scalar: equal
// for a transfer function linear over the data range, different where it bends.
TEST(PtApproximations, PreClassificationDiffersOnlyWhereTheTransferFunctionBends) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 48);
  const auto vols = bendingScene(3);
  spec.transfer_function.points = {point(0.0, {0.1, 0.2, 0.9}, 0.2), point(1.0, {0.9, 0.3, 0.1}, 2.5)};
  const auto linear = difference(renderPt(spec, vols, approx({{"tf", "pre"}})), renderPt(spec, vols));
  bendingTransfer(spec);
  const auto bent = difference(renderPt(spec, vols, approx({{"tf", "pre"}})), renderPt(spec, vols));
  EXPECT_LE(linear.maxAbs, 2e-4);
  EXPECT_GT(bent.maxAbs, 0.02);
}

// Gouraud's error concentrates where the transfer function bends: an
// optically thin volume (so opacity is nearly linear in thickness and only the
// colour interpolation errs), a scalar ramp along x and a colour kink at
// s = 0.5; columns near the kink versus far from it.
TEST(PtApproximations, GouraudDiffersMostWhereTheTransferFunctionBends) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 60);
  spec.view.eye = {0.2, 0.1, 5};
  spec.transfer_function.points = {point(0.0, {0.0, 0.0, 0.0}, 0.05), point(0.5, {1.0, 1.0, 1.0}, 0.05),
                                   point(1.0, {0.0, 0.0, 0.0}, 0.05)};
  const std::vector<Volume> vols = {cubeVolume(4, [](const glm::dvec3& p) { return 0.5 + 0.5 * p.x; })};
  const auto exact = renderPt(spec, vols), gouraud = renderPt(spec, vols, approx({{"integration", "gouraud"}}));
  const Camera cam(spec.view, spec.image);
  double nearKink = 0, farFromKink = 0;
  int nNear = 0, nFar = 0;
  for (int j = 12; j < 48; ++j)
    for (int i = 0; i < 60; ++i) {
      const Ray r = cam.rayThrough(cam.samplePosition(i, j).x, cam.samplePosition(i, j).y);
      const double x = r.origin.x + r.direction.x * (r.origin.z / -r.direction.z);  // where the ray meets z = 0
      if (std::fabs(x) > 0.9) continue;
      double e = 0;
      for (int k = 0; k < 3; ++k) e += std::fabs(exact.at(i, j)[k] - gouraud.at(i, j)[k]);
      if (std::fabs(x) < 0.25) nearKink += e, ++nNear;
      else if (std::fabs(x) > 0.5) farFromKink += e, ++nFar;
    }
  ASSERT_GT(nNear, 0);
  ASSERT_GT(nFar, 0);
  EXPECT_GT(nearKink / nNear, 2 * farFromKink / nFar) << nearKink / nNear << " vs " << farFromKink / nFar;
}

TEST(PtApproximations, LinearOpacityIsNeverMoreTransparent) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 32);
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  const auto expImg = renderPt(spec, vols), linImg = renderPt(spec, vols, approx({{"opacity", "linear"}}));
  double gain = 0, loss = 0;
  for (size_t p = 3; p < expImg.rgba.size(); p += 4) {
    gain = std::max(gain, double(linImg.rgba[p] - expImg.rgba[p]));
    loss = std::max(loss, double(expImg.rgba[p] - linImg.rgba[p]));
  }
  EXPECT_GT(gain, 0.02);  // 1 - e^{-x} < min(x, 1)
  EXPECT_LE(loss, 1e-5);
}

TEST(PtApproximations, AverageIsExactForAHomogeneousVolume) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Perspective, 32);
  spec.transfer_function.points = {point(0.0, {0.9, 0.5, 0.2}, 0.8)};
  const std::vector<Volume> vols = {cubeVolume(2, [](const glm::dvec3&) { return 0.3; })};
  EXPECT_LE(difference(renderPt(spec, vols, approx({{"integration", "average"}})), renderPt(spec, vols)).maxAbs, 1e-5);
  bendingTransfer(spec);
  const auto bent = bendingScene(3);
  EXPECT_GT(difference(renderPt(spec, bent, approx({{"integration", "average"}})), renderPt(spec, bent)).maxAbs, 0.01);
}

TEST(PtApproximations, VtkPresetRendersAndDiffers) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Perspective, 32);
  bendingTransfer(spec);
  const auto vols = bendingScene(3);
  const auto d = difference(renderPt(spec, vols, approx({{"preset", "vtk"}})), renderPt(spec, vols));
  EXPECT_GT(d.maxAbs, 0.01);
  EXPECT_LT(d.maxAbs, 0.7);
}

TEST(PtRenderer, RefusesWhatItCannotDraw) {
  VKVR_REQUIRE_VULKAN();
  Spec spec = cubeSpec(Projection::Orthographic, 8);
  bendingTransfer(spec);
  const auto vols = bendingScene(1);
  EXPECT_THROW(renderPt(spec, vols, approx({{"integration", "preint:64"}, {"tf", "pre"}})), InputError);
  EXPECT_THROW(renderPt(spec, vols, approx({{"integration", "preint:64"}, {"opacity", "linear"}})), InputError);
  EXPECT_THROW(renderPt(spec, vols, approx({{"preset", "vtk"}, {"integration", "preint:64"}, {"tf", "post"}})),
               InputError);
  spec.transfer_function.points.clear();
  EXPECT_THROW(renderPt(spec, vols), InputError);
  // As many points as the device's uniform buffers hold render; one more is refused.
  const size_t maxPoints = test::renderer()->maxTransferFunctionPoints();
  ASSERT_GE(maxPoints, 512u);  // Vulkan's least maxUniformBufferRange, 16 KiB
  if (maxPoints <= 4096) {
    for (size_t i = 0; i < maxPoints; ++i) spec.transfer_function.points.push_back(point(double(i) / maxPoints, {0.5, 0.5, 0.5}, 1.0));
    EXPECT_NO_THROW(renderPt(spec, vols));
    spec.transfer_function.points.push_back(point(1.0, {0.5, 0.5, 0.5}, 1.0));
    EXPECT_THROW(renderPt(spec, vols), InputError);
  }
}

}  // namespace
}  // namespace vkvr
