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
#include <map>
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

// The same level set |p|^2 = 0.5 under fixed steps, surface_step=exact,
// through a volume that only absorbs, its extinction constant over the
// field's range, on a black background, compared in colour (fixed steps
// integrate such a volume exactly, but for the part step behind the last
// sample before the exit, which darkens only the black behind it and shows
// in the alpha alone): each step cut at the trilinear interpolant's root in
// the cell pieces it spans, the volume in front of it integrated by the
// partial step, as the exact integrator crosses it. Opaque unlit orthographic, and at opacity 0.4, lit (the
// surface only), in perspective with trapezoid steps.
struct FixedIsoCase {
  std::string name;
  Projection projection;
  double opacity;
  bool lit;
  std::map<std::string, std::string> approx;
};
class RaymarchFixedStepIsosurfaces : public ::testing::TestWithParam<FixedIsoCase> {};

TEST_P(RaymarchFixedStepIsosurfaces, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_RAYMARCHER();
  const FixedIsoCase& c = GetParam();
  Spec spec = latticeSpec(c.projection, 24);
  spec.transfer_function.points = {point(0.0, {0, 0, 0}, 0.6), point(3.0, {0, 0, 0}, 0.6)};
  spec.background.color = {0, 0, 0};
  if (c.lit) spec.lighting = test::objectLighting();
  spec.dataset.grids[0].shaded = false;  // the surface lit, the volume not (fixed steps would shade it approximately)
  Volume v = test::latticeVolume({7, 7, 7}, [](const glm::dvec3& p) { return glm::dot(p, p); });
  v.grid = 0;
  SceneObjects objects;
  objects.isosurfaces = {{0, {v}, 0.5, c.opacity, {0.95, 0.4, 0.3}, c.lit, false}};
  ExactOptions o;
  o.threads = 2;
  const ImageRGBA rm = march(spec, {v}, objects, c.approx), exact = renderExact(spec, {v}, objects, o);
  double maxAbs = 0, sum = 0;
  int shown = 0;  // pixels the surface lies on
  for (int y = 0; y < rm.height; ++y)
    for (int x = 0; x < rm.width; ++x) {
      shown += exact.at(x, y)[0] > 0;
      for (int ch = 0; ch < 3; ++ch) {
        const double e = std::fabs(double(rm.at(x, y)[ch]) - double(exact.at(x, y)[ch]));
        maxAbs = std::max(maxAbs, e);
        sum += e;
      }
    }
  EXPECT_GT(shown, 40);
  EXPECT_LE(maxAbs, 2e-5) << "mean " << sum / (3.0 * rm.width * rm.height);
  EXPECT_GT(difference(rm, march(spec, {v}, {}, c.approx)).maxAbs, 0.1);  // the surface shows
  std::printf("fixed steps (%s), %s opacity %g %s: raymarch vs exact colour max abs %.3g, mean abs %.3g, surface on "
              "%d pixels\n",
              c.approx.at("step").c_str(), c.projection == Projection::Perspective ? "perspective" : "orthographic",
              c.opacity, c.lit ? "lit" : "unlit", maxAbs, sum / (3.0 * rm.width * rm.height), shown);
}

INSTANTIATE_TEST_SUITE_P(
    RaymarchObjects, RaymarchFixedStepIsosurfaces,
    ::testing::Values(FixedIsoCase{"OpaqueOrthographic", Projection::Orthographic, 1.0, false, {{"step", "0.5vox"}}},
                      FixedIsoCase{"TranslucentPerspectiveLitTrapezoid", Projection::Perspective, 0.4, true,
                                   {{"step", "0.37"}, {"integration", "trapezoid"}}}),
    [](const ::testing::TestParamInfo<FixedIsoCase>& info) { return info.param.name; });

// The isosurface z = v of the field s = z through the homogeneous slab
// above (orthographic down -z: the ray enters at depth 0 where s = 1, the
// surface at depth L = 1 - v), fixed steps D, samples at depths D, 2D, ...
// surface_step=exact stops at the crossing: P(L). last_sample, VTK's
// isosurface blend mode, sees the crossing only at the first sample past it
// and draws the surface there: P(L'), L' = (floor(L / D) + 1) D, the volume
// over the part step behind the surface added. A crossing before the first
// sample is never seen (that sample's scalar starts the ray's interval); of
// two isovalues passed in one step the nearer is drawn at the sample, the
// other one a sample later.
TEST_F(RaymarchSlabInFrontOfAPlane, LastSampleDrawsAnIsosurfaceAtTheSamplePastIt) {
  VKVR_REQUIRE_RAYMARCHER();
  Spec s = spec();
  s.transfer_function.points = {point(-1.0, kColor, kTau), point(1.0, kColor, kTau)};
  Volume z = test::latticeVolume({5, 5, 5}, [](const glm::dvec3& p) { return p.z; });
  z.grid = 0;
  const auto iso = [&](double value, double opacity, glm::dvec3 color) {
    return IsosurfaceField{0, {z}, value, opacity, color, false, false};
  };
  struct Case {
    std::string step;
    double zIso, lastL;
  };
  const Case cases[] = {{"0.2", 0.5, 0.6}, {"0.3", -0.05, 1.2}, {"0.25", 0.3, 0.75}};
  for (const Case& c : cases) {
    SceneObjects objects;
    objects.isosurfaces = {iso(c.zIso, 1.0, kPlane)};
    std::map<std::string, std::string> exact = {{"step", c.step}}, last = exact;
    last["surface_step"] = "last_sample";
    const ImageRGBA e = march(s, {z}, objects, exact), l = march(s, {z}, objects, last);
    EXPECT_LE(error(e, s, 1.0 - c.zIso), 2e-5) << c.step << " exact, isosurface z = " << c.zIso;
    EXPECT_LE(error(l, s, c.lastL), 2e-5) << c.step << " last_sample, isosurface z = " << c.zIso;
    std::printf("step=%s, isosurface z = %g: exact L = %g, last_sample L' = %g, pixel differs by %.3g\n",
                c.step.c_str(), c.zIso, 1.0 - c.zIso, c.lastL, difference(e, l).maxAbs);
  }
  // Before the first sample (depth 0.5): not drawn, the picture without it.
  SceneObjects early;
  early.isosurfaces = {iso(0.8, 1.0, kPlane)};
  const std::map<std::string, std::string> half = {{"step", "0.5"}, {"surface_step", "last_sample"}};
  EXPECT_LE(difference(march(s, {z}, early, half), march(s, {z}, {}, {{"step", "0.5"}})).maxAbs, 1e-6);
  // z = 0.5 (opacity 0.5, colour a) and z = 0.45 (opaque, b) both passed
  // between depths 0.4 and 0.6: a at 0.6, b at 0.8.
  const glm::dvec3 a(0.2, 0.9, 0.4);
  SceneObjects two;
  two.isosurfaces = {iso(0.5, 0.5, a), iso(0.45, 1.0, kPlane)};
  two.isosurfaces[1].object = 1;
  const ImageRGBA l = march(s, {z}, two, {{"step", "0.2"}, {"surface_step", "last_sample"}});
  const double T6 = std::exp(-kTau * 0.6), T2 = std::exp(-kTau * 0.2);
  const glm::dvec3 g = s.optical_model.glow == Glow::WilliamsMax ? kColor * kTau : kColor;
  const glm::dvec3 want = g * (1 - T6) / kTau + T6 * (0.5 * a + 0.5 * (g * (1 - T2) / kTau + T2 * kPlane));
  double err = 0;
  for (int y = 0; y < l.height; ++y)
    for (int x = 0; x < l.width; ++x)
      for (int ch = 0; ch < 3; ++ch) err = std::max(err, std::fabs(double(l.at(x, y)[ch]) - want[ch]));
  EXPECT_LE(err, 2e-5) << "two isovalues in one step";
}

// Without objects last_sample has nothing to stop at; more than four
// isosurfaces of the marched field: both refused, naming the key.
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
  for (int i = 0; i < 5; ++i) iso.isosurfaces.push_back({i, {v}, 0.1 * (i + 1), 1.0, {1, 1, 1}, false, false});
  EXPECT_EQ(where(iso, {{"step", "0.5vox"}}), "/objects/4");  // more than four of the marched field
}

}  // namespace
}  // namespace vkvr
