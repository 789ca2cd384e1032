// The projected-tetrahedra renderer's objects (issue 20) against the exact
// CPU integrator (tests/exact/shaded_scenes_test.cpp checks it against
// closed forms): opaque meshes in front of and inside a volume and one that
// misses it, face and vertex normals, lit and unlit, both projections; the
// isosurfaces of the projected field, opaque and semi-transparent. All-exact
// settings must agree to the bound of the unshaded images
// (pt_renderer_test.cpp's MatchesExact: 1e-4 per channel). objects=depth_test
// must differ, in the direction it errs, where a tet straddles the surface,
// and agree where none does.
#include <cstdio>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "exact/exact_integrator.h"
#include "mesh/objects.h"
#include "object_test_scenes.h"
#include "pt_test_scenes.h"
#include "raymarch_test_scenes.h"
#include "util/error.h"
#include "vk/pt/approximations.h"

namespace vkvr {
namespace {

using test::bendingField;
using test::bendingTransfer;
using test::cubeSpec;
using test::cubeVolume;
using test::difference;
using test::sphere;

constexpr double kExactBound = 1e-4;  // pt_renderer_test.cpp's MatchesExact

ImageRGBA renderPt(const Spec& spec, const std::vector<Volume>& vols, const SceneObjects& objects,
                   const pt::Approximations& a = {}) {
  return test::renderer()->render(spec, vols, objects, a).image;
}
ImageRGBA renderExactImage(const Spec& spec, const std::vector<Volume>& vols, const SceneObjects& objects) {
  ExactOptions o;
  o.threads = 2;
  return renderExact(spec, vols, objects, o);
}

std::vector<Volume> bendingScene() {
  Volume v = cubeVolume(4, bendingField);
  v.grid = 0;
  return {v};
}
Spec sceneSpec(Projection projection, bool lit, int size = 40) {
  Spec s = cubeSpec(projection, size);
  s.dataset.grids.resize(1);
  bendingTransfer(s);
  if (lit) s.lighting = test::objectLighting();
  return s;
}


// Pixels where a and b differ by more than tol, and the largest difference.
int differing(const ImageRGBA& a, const ImageRGBA& b, double tol) {
  int n = 0;
  for (size_t i = 0; i < a.rgba.size(); i += 4)
    for (int c = 0; c < 4; ++c)
      if (std::fabs(double(a.rgba[i + size_t(c)]) - double(b.rgba[i + size_t(c)])) > tol) {
        ++n;
        break;
      }
  return n;
}

struct MeshCase {
  Projection projection;
  bool vertexNormals, lit;
};
class OpaqueMeshes : public ::testing::TestWithParam<MeshCase> {};

// A sphere inside the cube, one in front of it (partly outside it), one
// beside it that misses it: PT equals the exact integrator.
TEST_P(OpaqueMeshes, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  const MeshCase c = GetParam();
  const Spec spec = sceneSpec(c.projection, c.lit);
  const auto vols = bendingScene();
  SceneObjects objects;
  objects.surfaces = {sphere(0.45, {0.1, -0.05, 0.2}, c.vertexNormals, c.lit),
                      sphere(0.3, {-0.5, 0.4, 1.3}, c.vertexNormals, c.lit, {0.9, 0.3, 0.2}),
                      sphere(0.12, {1.3, -1.2, 0.0}, c.vertexNormals, c.lit, {0.3, 0.3, 0.9})};
  const ImageRGBA pt = renderPt(spec, vols, objects), exact = renderExactImage(spec, vols, objects);
  const auto d = difference(pt, exact);
  EXPECT_GT(d.pixels, 600);
  // Coverage is the exact integrator's ray-triangle test in the fragment, so
  // a sample next to a crease takes its own face's normal (the rasterizer's
  // fixed-point edges, 1/256 pixel on lavapipe, gave one pixel of 788 the
  // neighbour's: 0.042, lit face normals, orthographic).
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  EXPECT_LE(d.meanAbs, 1e-6);
  // The spheres changed the picture.
  EXPECT_GT(differing(pt, renderPt(spec, vols, {}), 0.05), 100);
  std::printf("%s %s normals %s: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
              c.projection == Projection::Perspective ? "perspective" : "orthographic",
              c.vertexNormals ? "vertex" : "face", c.lit ? "lit" : "unlit", d.maxAbs, d.meanAbs, (long long)d.pixels);
}

INSTANTIATE_TEST_SUITE_P(PtObjects, OpaqueMeshes,
                         ::testing::Values(MeshCase{Projection::Orthographic, false, false},
                                           MeshCase{Projection::Orthographic, false, true},
                                           MeshCase{Projection::Orthographic, true, true},
                                           MeshCase{Projection::Perspective, false, false},
                                           MeshCase{Projection::Perspective, false, true},
                                           MeshCase{Projection::Perspective, true, true}));

class DepthTest : public ::testing::TestWithParam<Projection> {};

// A black unlit sphere inside the volume: every covered pixel's ray meets a
// tet that straddles the surface, and depth_test keeps that tet's whole
// segment, so it adds the light of the part behind the surface: brighter,
// never darker. A sphere behind the volume: no tet straddles it, and the two
// agree.
TEST_P(DepthTest, AddsTheStraddlingTetsLightAndNothingElse) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(GetParam(), false);
  const auto vols = bendingScene();
  pt::Approximations depthTest;
  depthTest.objects = pt::ObjectDepth::DepthTest;
  SceneObjects inside;
  inside.surfaces = {sphere(0.6, {0.0, 0.0, 0.0}, false, false, glm::dvec3(0.0))};
  const ImageRGBA exact = renderPt(spec, vols, inside), approx = renderPt(spec, vols, inside, depthTest);
  int brighter = 0;
  for (size_t i = 0; i < exact.rgba.size(); i += 4)
    for (int c = 0; c < 3; ++c) {
      const double e = exact.rgba[i + size_t(c)], a = approx.rgba[i + size_t(c)];
      EXPECT_GE(a, e - 1e-6) << "texel " << i / 4 << " channel " << c;
      brighter += a > e + 1e-3;
    }
  EXPECT_GT(brighter, 100);
  const auto d = difference(approx, exact);
  std::printf("%s: depth_test vs exact max abs %.3g, mean abs %.3g over %lld pixels, %d channels brighter by > 1e-3\n",
              GetParam() == Projection::Perspective ? "perspective" : "orthographic", d.maxAbs, d.meanAbs,
              (long long)d.pixels, brighter);
  EXPECT_LE(difference(exact, renderExactImage(spec, vols, inside)).maxAbs, kExactBound);

  SceneObjects behind;
  behind.surfaces = {sphere(0.5, {0.2, 0.1, -2.0}, false, false)};
  const ImageRGBA exactBehind = renderPt(spec, vols, behind);
  EXPECT_LE(difference(exactBehind, renderPt(spec, vols, behind, depthTest)).maxAbs, 1e-6);
  EXPECT_GT(differing(exactBehind, renderPt(spec, vols, {}), 0.01), 20);  // the sphere shows through the volume
}

INSTANTIATE_TEST_SUITE_P(PtObjects, DepthTest, ::testing::Values(Projection::Orthographic, Projection::Perspective));

struct IsoCase {
  Projection projection;
  double opacity;
  bool lit;
};
class Isosurfaces : public ::testing::TestWithParam<IsoCase> {};

// The level set |p|^2 = 0.5 of a radial field (a sphere, planar in each
// tet) seen through a thin volume, crossed in the fragments: opaque or
// composited with its opacity, lit with the tet's gradient or not, as the
// exact integrator crosses it per ray.
TEST_P(Isosurfaces, AgreeWithTheCpuIntegrator) {
  VKVR_REQUIRE_VULKAN();
  const IsoCase c = GetParam();
  Spec spec = sceneSpec(c.projection, c.lit);
  spec.transfer_function.points = {test::point(0.0, {0.9, 0.8, 0.2}, 0.3), test::point(1.0, {0.2, 0.5, 0.9}, 0.9),
                                   test::point(3.0, {0.6, 0.3, 0.3}, 0.2)};
  Volume v = cubeVolume(5, [](const glm::dvec3& p) { return glm::dot(p, p); });
  v.grid = 0;
  const std::vector<Volume> vols = {v};
  SceneObjects objects;
  objects.isosurfaces.push_back({0, vols, 0.5, c.opacity, {0.9, 0.2, 0.4}, c.lit, false});
  const ImageRGBA pt = renderPt(spec, vols, objects), exact = renderExactImage(spec, vols, objects);
  const auto d = difference(pt, exact);
  EXPECT_GT(d.pixels, 600);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
  EXPECT_GT(differing(pt, renderPt(spec, vols, {}), 1e-3), 120);  // the surface shows
  std::printf("%s opacity %g %s: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
              c.projection == Projection::Perspective ? "perspective" : "orthographic", c.opacity,
              c.lit ? "lit" : "unlit", d.maxAbs, d.meanAbs, (long long)d.pixels);
}

INSTANTIATE_TEST_SUITE_P(PtObjects, Isosurfaces,
                         ::testing::Values(IsoCase{Projection::Orthographic, 1.0, false},
                                           IsoCase{Projection::Orthographic, 0.4, false},
                                           IsoCase{Projection::Orthographic, 0.4, true},
                                           IsoCase{Projection::Perspective, 1.0, true},
                                           IsoCase{Projection::Perspective, 0.4, false},
                                           IsoCase{Projection::Perspective, 0.4, true}));

// An opaque isosurface of a field PT does not project (a grid of its own):
// marching-tetrahedra triangles, exact in its linear tets, drawn as an
// opaque mesh with each tet's -grad s as the face normal.
TEST(PtObjects, AnOpaqueIsosurfaceOfAnotherFieldIsItsMarchingTetrahedra) {
  VKVR_REQUIRE_VULKAN();
  for (bool lit : {false, true})
    for (Projection projection : {Projection::Orthographic, Projection::Perspective}) {
      const Spec spec = sceneSpec(projection, lit);
      const auto vols = bendingScene();
      SceneObjects objects;
      objects.isosurfaces.push_back(
          {0, {cubeVolume(5, [](const glm::dvec3& p) { return glm::dot(p, p); }, 0.9)}, 0.4, 1.0, {0.9, 0.2, 0.4}, lit, false});
      const ImageRGBA pt = renderPt(spec, vols, objects), exact = renderExactImage(spec, vols, objects);
      const auto d = difference(pt, exact);
      EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
      EXPECT_LE(d.meanAbs, 1e-6);
      EXPECT_GT(differing(pt, renderPt(spec, vols, {}), 0.05), 100);
      std::printf("marching tetrahedra, %s %s: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
                  projection == Projection::Perspective ? "perspective" : "orthographic", lit ? "lit" : "unlit", d.maxAbs,
                  d.meanAbs, (long long)d.pixels);
    }
}

// An opaque isosurface of a trilinear grid: refused by default (its surface
// is the trilinear interpolant's cubic level set), and under isosurface=split
// drawn as the marching-tetrahedra surface of the lattice's tet split. Where
// the field is linear the split's interpolant is the field, so that surface is
// exact; where it is curved it converges to the trilinear one as the lattice
// is refined.
TEST(PtObjects, ATrilinearGridsIsosurfaceIsRefusedOrDrawnAsItsSplits) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(Projection::Perspective, true);
  const auto vols = bendingScene();
  pt::Approximations split;
  split.isosurface = pt::IsosurfaceMesh::Split;
  const auto iso = [](Volume field, double value) {
    SceneObjects o;
    o.isosurfaces.push_back({0, {std::move(field)}, value, 1.0, {0.9, 0.2, 0.4}, true, false});
    return o;
  };
  const SceneObjects planar =
      iso(test::latticeVolume({5, 5, 5}, [](const glm::dvec3& p) { return p.x + 0.5 * p.y - 0.3 * p.z; }), 0.1);
  try {
    renderPt(spec, vols, planar);
    FAIL() << "a trilinear grid's isosurface drawn by default";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/objects/0/grid"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("isosurface=split"), std::string::npos) << e.what();
  }
  const auto flat = difference(renderPt(spec, vols, planar, split), renderExactImage(spec, vols, planar));
  EXPECT_GT(flat.pixels, 600);
  EXPECT_LE(flat.maxAbs, kExactBound) << "mean " << flat.meanAbs;
  double mean[2];
  for (int k = 0; k < 2; ++k) {
    const int n = k == 0 ? 5 : 17;
    // Not |p|^2: a sum of one-variable terms is linear in each cell once
    // interpolated, so its split would be exact; xy and yz make it bilinear.
    const SceneObjects ball = iso(test::latticeVolume({n, n, n}, [](const glm::dvec3& p) {
      return glm::dot(p, p) + 0.8 * p.x * p.y + 0.6 * p.y * p.z;
    }), 0.5);
    mean[k] = difference(renderPt(spec, vols, ball, split), renderExactImage(spec, vols, ball)).meanAbs;
    std::printf("isosurface=split, |p|^2 + 0.8 xy + 0.6 yz = 0.5 on %d^3 samples: pt vs exact mean abs %.3g\n", n,
                mean[k]);
  }
  EXPECT_GT(mean[0], 10 * kExactBound) << "the split's surface is not the trilinear one";
  // The faces' normals err as h, the positions as h^2: a quarter of h, at most 0.4 of the error.
  EXPECT_LT(mean[1], 0.4 * mean[0]) << "and approaches it as the lattice is refined";
}

// Two isosurfaces and a sphere together: the crossings sorted within each
// segment, the sphere ending the rays.
TEST(PtObjects, IsosurfacesAndAMeshTogether) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(Projection::Perspective, true);
  const auto vols = bendingScene();
  SceneObjects objects;
  objects.surfaces = {sphere(0.45, {0.1, -0.05, 0.2}, true, true)};
  objects.isosurfaces.push_back({1, vols, 0.45, 0.3, {0.9, 0.2, 0.4}, true, false});
  objects.isosurfaces.push_back({2, vols, 0.6, 0.5, {0.2, 0.4, 0.9}, false, false});
  const auto d = difference(renderPt(spec, vols, objects), renderExactImage(spec, vols, objects));
  EXPECT_GT(d.pixels, 600);
  EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
}

// Point lights on objects: an unshaded volume with a lit sphere (vertex
// normals) and a lit semi-transparent isosurface of the projected field,
// under a point light close to them (so its direction varies across each
// surface) and a headlight. The objects are lit at their points, per fragment
// and per crossing, so PT equals the exact integrator; only a shaded volume
// under a point light is refused (PtShading.RefusesPointLights...).
TEST(PtObjects, PointLightsLightObjectsExactly) {
  VKVR_REQUIRE_VULKAN();
  for (const Projection p : {Projection::Orthographic, Projection::Perspective}) {
    Spec spec = sceneSpec(p, true, 36);
    spec.dataset.grids[0].shaded = false;
    spec.lighting.lights = {{"point", {0.9, 0.7, 1.1}, {1.0, 0.9, 0.8}}, {"headlight", {}, {0.3, 0.3, 0.3}}};
    const auto vols = bendingScene();
    SceneObjects objects;
    objects.surfaces = {sphere(0.45, {0.1, -0.05, 0.2}, true, true)};
    objects.isosurfaces.push_back({1, vols, 0.45, 0.5, {0.9, 0.2, 0.4}, true, false});
    const ImageRGBA pt = renderPt(spec, vols, objects), exact = renderExactImage(spec, vols, objects);
    const auto d = difference(pt, exact);
    EXPECT_GT(d.pixels, 500);
    EXPECT_LE(d.maxAbs, kExactBound) << "mean " << d.meanAbs;
    // The point light lights them: without it the picture changes.
    Spec headlightOnly = spec;
    headlightOnly.lighting.lights.erase(headlightOnly.lighting.lights.begin());
    EXPECT_GT(differing(pt, renderPt(headlightOnly, vols, objects), 0.05), 40);  // 74, 64 pixels here
    std::printf("%s, point light on objects: pt vs exact max abs %.3g, mean abs %.3g over %lld pixels\n",
                p == Projection::Perspective ? "perspective" : "orthographic", d.maxAbs, d.meanAbs,
                (long long)d.pixels);
  }
}

// A meshed isosurface (a grid of its own) listed before a crossed one: the
// crossed one's value, opacity and colour are its own, not the earlier one's.
TEST(PtObjects, AMeshedIsosurfaceBeforeACrossedOneLeavesItItsOwnEntry) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(Projection::Orthographic, false);
  const auto vols = bendingScene();
  SceneObjects objects;
  objects.isosurfaces.push_back(
      {0, {cubeVolume(5, [](const glm::dvec3& p) { return glm::dot(p, p); }, 0.9)}, 0.2, 1.0, {0.9, 0.2, 0.4}, false, false});
  objects.isosurfaces.push_back({1, vols, 0.45, 0.3, {0.2, 0.4, 0.9}, false, false});
  const ImageRGBA pt = renderPt(spec, vols, objects), exact = renderExactImage(spec, vols, objects);
  EXPECT_EQ(differing(pt, exact, kExactBound), 0) << "max " << difference(pt, exact).maxAbs;
}

// An isovalue outside the field's range: loadObjects warns and leaves the
// surface empty (tests/exact/shaded_scenes_test.cpp), and PT draws the
// volume alone, as the exact integrator does.
TEST(PtObjects, AnEmptyIsosurfaceDrawsNothing) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(Projection::Orthographic, false);
  const auto vols = bendingScene();
  SceneObjects objects;
  objects.isosurfaces.push_back({0, {}, 7.0, 1.0, {0.9, 0.2, 0.4}, false, true});
  EXPECT_EQ(renderPt(spec, vols, objects).rgba, renderPt(spec, vols, {}).rgba);
}

void expectRefused(const Spec& spec, const std::vector<Volume>& vols, const SceneObjects& objects,
                   const pt::Approximations& a, const std::string& key) {
  try {
    renderPt(spec, vols, objects, a);
    FAIL() << "no error for " << key;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(PtObjects, WhatItCannotDrawExactlyIsRefusedNamingTheKey) {
  VKVR_REQUIRE_VULKAN();
  const Spec spec = sceneSpec(Projection::Orthographic, false);
  const auto vols = bendingScene();
  SceneObjects mesh;
  mesh.surfaces = {sphere(0.45, {0.1, -0.05, 0.2}, false, false)};
  pt::Approximations screen;
  screen.interp = pt::Interpolation::Screen;
  expectRefused(spec, vols, mesh, screen, "/renderer/approximations/interp");
  pt::Approximations gouraud;
  gouraud.integration = pt::Integration::Gouraud;
  expectRefused(spec, vols, mesh, gouraud, "/renderer/approximations/integration");
  // A semi-transparent isosurface of another field than the one projected.
  SceneObjects other;
  other.isosurfaces.push_back({0, {cubeVolume(4, [](const glm::dvec3& p) { return p.x; })}, 0.1, 0.5, {1, 1, 1}, false, false});
  expectRefused(spec, vols, other, {}, "/objects/0/opacity");
  SceneObjects iso;
  iso.isosurfaces.push_back({0, vols, 0.5, 1.0, {1, 1, 1}, false, false});
  pt::Approximations pre;
  pre.tf = pt::TransferOrder::Pre;
  expectRefused(spec, vols, iso, pre, "/renderer/approximations/tf");
}

}  // namespace
}  // namespace vkvr
