// The ray marcher's objects (issue 20): opaque meshes in front of and inside a
// lattice volume and one that misses it, lit and unlit, both projections, and
// an isosurface of the marched field, opaque and at opacity 0.4, against the
// exact CPU integrator (step=cells, surface_step=exact: the volume's 1e-4
// bound, raymarch_renderer_test.cpp's). surface_step=last_sample
// against the closed form of a homogeneous slab in front of a plane: it loses
// exactly the partial step (cell piece) in front of the surface, and nothing
// where a sample (cell boundary) lies on it.
#include <cmath>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "exact/exact_integrator.h"
#include "mesh/objects.h"
#include "object_test_scenes.h"
#include "raymarch_test_scenes.h"
#include "util/error.h"

namespace vkvr {
namespace {

using test::bentField;
using test::bentTransfer;
using test::cubeSpec;
using test::difference;
using test::point;
using test::sphere;

constexpr double kExactBound = 1e-4;  // raymarch_renderer_test.cpp's step=cells bound

ImageRGBA march(const Spec& spec, const std::vector<Volume>& vols, const SceneObjects& objects,
                const std::map<std::string, std::string>& approx = {}) {
  return test::raymarcher()->render(spec, vols, objects, raymarch::parseApproximations(approx)).image;
}

Spec latticeSpec(Projection projection, int size) {
  Spec s = cubeSpec(projection, size);
  s.renderer.method = "raymarch";
  s.dataset.grids.resize(1);
  s.dataset.grids[0].interpolation = "trilinear";
  return s;
}

struct MeshCase {
  Projection projection;
  bool lit;
};
class RaymarchOpaqueMeshes : public ::testing::TestWithParam<MeshCase> {};

// A sphere inside the lattice, one in front of it (partly outside it), one
// beside it that misses it: step=cells equals the exact integrator.
TEST_P(RaymarchOpaqueMeshes, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  const MeshCase c = GetParam();
  Spec spec = latticeSpec(c.projection, 32);
  bentTransfer(spec);
  if (c.lit) spec.lighting = test::objectLighting();
  Volume v = test::latticeVolume({6, 7, 5}, bentField);
  v.grid = 0;
  SceneObjects objects;
  objects.surfaces = {sphere(0.45, {0.1, -0.05, 0.2}, true, c.lit), sphere(0.3, {-0.5, 0.4, 1.3}, true, c.lit, {0.9, 0.3, 0.2}),
                      sphere(0.12, {1.3, -1.2, 0.0}, true, c.lit, {0.3, 0.3, 0.9})};
  ExactOptions o;
  o.threads = 2;
  const ImageRGBA rm = march(spec, {v}, objects), exact = renderExact(spec, {v}, objects, o);
  const auto d = difference(rm, exact);
  EXPECT_GT(d.pixels, 300);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  // The spheres changed the picture.
  EXPECT_GT(difference(rm, march(spec, {v}, {})).maxAbs, 0.2);
  std::printf("%s %s: raymarch vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
              c.projection == Projection::Perspective ? "perspective" : "orthographic", c.lit ? "lit" : "unlit",
              d.maxAbs, d.meanAbs, (long long)d.pixels);
}

INSTANTIATE_TEST_SUITE_P(RaymarchObjects, RaymarchOpaqueMeshes,
                         ::testing::Values(MeshCase{Projection::Orthographic, false}, MeshCase{Projection::Orthographic, true},
                                           MeshCase{Projection::Perspective, false}, MeshCase{Projection::Perspective, true}));

// A homogeneous slab, the lattice [-1, 1]^3 (5 samples per axis: cell
// boundaries every 0.5) of one scalar, seen orthographically down -z from
// z = 5 (the ray enters at t = 4), and an unlit plane z = zPlane across the
// image, colour b. What reaches the eye after a length L of the slab:
//   P(L) = g (1 - exp(-tau L)) / tau + exp(-tau L) b   (g the glow).
// surface_step=exact integrates L = 1 - zPlane; last_sample stops at the
// last sample (cell boundary) before the plane, so it has the slab's light
// over the whole steps only: P(n D) with n = floor(L / D).
class RaymarchSlabInFrontOfAPlane : public ::testing::Test {
 protected:
  static constexpr double kTau = 1.5;
  const glm::dvec3 kColor{0.9, 0.6, 0.2}, kPlane{0.1, 0.3, 0.8};

  Spec spec() const {
    Spec s = latticeSpec(Projection::Orthographic, 8);
    s.view.eye = {0, 0, 5};
    s.view.left = s.view.bottom = -0.8;
    s.view.right = s.view.top = 0.8;
    s.transfer_function.points = {point(0.0, kColor, kTau), point(1.0, kColor, kTau)};
    return s;
  }
  Volume slab() const { return test::latticeVolume({5, 5, 5}, [](const glm::dvec3&) { return 0.5; }); }
  SceneObjects plane(double z) const {
    OpaqueSurface p;
    p.mesh.points = {{-3, -3, z}, {3, -3, z}, {3, 3, z}, {-3, 3, z}};
    p.mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
    p.color = kPlane;
    SceneObjects o;
    o.surfaces = {p};
    return o;
  }
  glm::dvec3 closedForm(const Spec& s, double L) const {
    const glm::dvec3 g = s.optical_model.glow == Glow::WilliamsMax ? kColor * kTau : kColor;
    return g * (1.0 - std::exp(-kTau * L)) / kTau + std::exp(-kTau * L) * kPlane;
  }
  // The worst channel error of every pixel against the closed form for L.
  double error(const ImageRGBA& image, const Spec& s, double L) const {
    const glm::dvec3 want = closedForm(s, L);
    double err = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const float* p = image.at(x, y);
        for (int c = 0; c < 3; ++c) err = std::max(err, std::fabs(double(p[c]) - want[c]));
        err = std::max(err, std::fabs(double(p[3]) - 1.0));  // opaque behind
      }
    return err;
  }
};

TEST_F(RaymarchSlabInFrontOfAPlane, LastSampleLosesThePartialStepOnly) {
  VKVR_REQUIRE_RAYMARCHER();
  const Spec s = spec();
  const std::vector<Volume> vols = {slab()};
  struct Case {
    std::string step;
    double zPlane, lastL;  // lastL: the volume last_sample integrates, n D
  };
  // The plane between samples (cell boundaries), then on one.
  const Case cases[] = {{"cells", 0.3, 0.5}, {"0.2", 0.5, 0.4}, {"0.3", -0.05, 0.9},
                        {"cells", 0.5, 0.5}, {"0.25", 0.5, 0.5}, {"0.125", 0.25, 0.75}};
  for (const Case& c : cases) {
    const SceneObjects objects = plane(c.zPlane);
    const double L = 1.0 - c.zPlane;
    std::map<std::string, std::string> exact = {{"step", c.step}}, last = exact;
    last["surface_step"] = "last_sample";
    const ImageRGBA e = march(s, vols, objects, exact), l = march(s, vols, objects, last);
    EXPECT_LE(error(e, s, L), 2e-5) << c.step << " exact, plane at z = " << c.zPlane;
    EXPECT_LE(error(l, s, c.lastL), 2e-5) << c.step << " last_sample, plane at z = " << c.zPlane;
    // What last_sample misses is the partial step's light: more of the plane
    // shows through, by its transmittance's complement.
    std::printf("step=%s, plane at z = %g: exact L = %g, last_sample L = %g, pixel differs by %.3g\n", c.step.c_str(),
                c.zPlane, L, c.lastL, difference(e, l).maxAbs);
    if (L == c.lastL) EXPECT_LE(difference(e, l).maxAbs, 2e-5) << c.step;
    else EXPECT_GT(difference(e, l).maxAbs, 0.02) << c.step;
  }
}

struct IsoCase {
  Projection projection;
  double opacity;
  bool lit;
};
class RaymarchIsosurfaces : public ::testing::TestWithParam<IsoCase> {};

// The level set |p|^2 = 0.5 of a radial field on a 7^3 lattice (each cell's
// trilinear interpolant, a cubic along the ray) seen through a thin volume,
// crossed per cell piece: opaque or composited with its opacity, lit with
// the interpolant's gradient or not, as the exact integrator crosses it.
TEST_P(RaymarchIsosurfaces, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  const IsoCase c = GetParam();
  Spec spec = latticeSpec(c.projection, 32);
  spec.transfer_function.points = {point(0.0, {0.9, 0.8, 0.2}, 0.3), point(1.0, {0.2, 0.5, 0.9}, 0.9),
                                   point(3.0, {0.9, 0.2, 0.3}, 0.1)};
  if (c.lit) spec.lighting = test::objectLighting();
  Volume v = test::latticeVolume({7, 7, 7}, [](const glm::dvec3& p) { return glm::dot(p, p); });
  v.grid = 0;
  SceneObjects objects;
  IsosurfaceField f;
  f.volumes = {v};
  f.value = 0.5;
  f.opacity = c.opacity;
  f.color = {0.95, 0.4, 0.3};
  f.shaded = c.lit;
  objects.isosurfaces = {f};
  ExactOptions o;
  o.threads = 2;
  const ImageRGBA rm = march(spec, {v}, objects), exact = renderExact(spec, {v}, objects, o);
  const auto d = difference(rm, exact);
  EXPECT_GT(d.pixels, 300);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  EXPECT_GT(difference(rm, march(spec, {v}, {})).maxAbs, 0.1);  // the surface shows
  std::printf("%s opacity %g %s: raymarch vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
              c.projection == Projection::Perspective ? "perspective" : "orthographic", c.opacity,
              c.lit ? "lit" : "unlit", d.maxAbs, d.meanAbs, (long long)d.pixels);
}

INSTANTIATE_TEST_SUITE_P(RaymarchObjects, RaymarchIsosurfaces,
                         ::testing::Values(IsoCase{Projection::Orthographic, 1.0, false},
                                           IsoCase{Projection::Perspective, 0.4, true}));

// An opaque isosurface of another trilinear field: refused by default (its
// surface is the trilinear interpolant's cubic level set), and under
// isosurface=split drawn as the marching-tetrahedra surface of the lattice's
// tet split, PT's key. For a field linear in x, y and z the split's
// interpolant is the field, so that surface is the trilinear one.
TEST(RaymarchObjects, AnotherTrilinearFieldsIsosurfaceIsRefusedOrDrawnAsItsSplits) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec spec = latticeSpec(Projection::Perspective, 24);
  bentTransfer(spec);
  spec.lighting = test::objectLighting();
  spec.dataset.grids[0].shaded = false;  // the plane lit, the volume not (the exact integrator's cost)
  Volume v = test::latticeVolume({6, 7, 5}, bentField);
  v.grid = 0;
  SceneObjects planar;
  planar.isosurfaces.push_back({0, {test::latticeVolume({5, 5, 5}, [](const glm::dvec3& p) {
                                  return p.x + 0.5 * p.y - 0.3 * p.z;
                                })},
                                0.1, 1.0, {0.9, 0.2, 0.4}, true, false});
  try {
    march(spec, {v}, planar);
    FAIL() << "a trilinear grid's isosurface drawn by default";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "/objects/0/grid");
    EXPECT_NE(std::string(e.what()).find("isosurface=split"), std::string::npos) << e.what();
  }
  ExactOptions o;
  o.threads = 2;
  const ImageRGBA rm = march(spec, {v}, planar, {{"isosurface", "split"}});
  const auto d = difference(rm, renderExact(spec, {v}, planar, o));
  EXPECT_GT(d.pixels, 150);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  EXPECT_GT(difference(rm, march(spec, {v}, {})).maxAbs, 0.2);  // the plane shows
  std::printf("isosurface=split, plane x + y/2 - 0.3 z = 0.1: raymarch vs exact max abs %.3g, mean abs %.3g over %lld "
              "pixels\n",
              d.maxAbs, d.meanAbs, (long long)d.pixels);
}

// Without objects last_sample has nothing to stop at; an isosurface of the
// marched field is crossed under step=cells only: both refused, naming the key.
TEST(RaymarchObjects, RefusesWhatItDoesNotDraw) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = latticeSpec(Projection::Orthographic, 8);
  bentTransfer(s);
  const Volume v = test::latticeVolume({4, 4, 4}, bentField);
  const auto where = [&](const SceneObjects& objects, const std::map<std::string, std::string>& approx) {
    try {
      march(s, {v}, objects, approx);
    } catch (const InputError& e) {
      return e.where();
    }
    return std::string("(rendered)");
  };
  EXPECT_EQ(where({}, {{"surface_step", "last_sample"}}), "/renderer/approximations/surface_step");
  SceneObjects iso;
  iso.isosurfaces.emplace_back();
  iso.isosurfaces[0].object = 0;
  iso.isosurfaces[0].volumes = {v};
  iso.isosurfaces[0].value = 0.5;
  EXPECT_EQ(where(iso, {{"step", "0.5vox"}}), "/objects/0");
}

}  // namespace
}  // namespace vkvr
