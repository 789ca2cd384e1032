// Where each ray's light mostly comes from (harness/visibility_peak.h),
// against closed forms: in a lattice holding a linear field s = x + y/2 + z/4
// (trilinear interpolation reproduces it) under a transfer function whose
// extinction is a thin tent of optical depth well under 1/2 around s*, tau T
// peaks at the tent's apex, where the ray crosses the plane s = s*.
#include <cmath>

#include <gtest/gtest.h>

#include "boundary_depth.h"
#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "visibility_peak.h"

namespace vkvr::harness {
namespace {

const glm::dvec3 kGradient(1.0, 0.5, 0.25);
constexpr double kApex = 0.1;

// A 5^3 lattice over [-0.5, 0.5]^3 holding s = kGradient . x.
Volume linearLattice() {
  Volume v;
  RegularGrid g;
  g.dims = {5, 5, 5};
  for (auto& c : g.coords) c = {-0.5, -0.25, 0.0, 0.25, 0.5};
  v.lattice = g;
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) v.scalar.push_back(glm::dot(kGradient, g.latticePoint(i, j, k)));
  return v;
}

TransferFunctionSpec tent(double height) {
  TransferFunctionSpec tf;
  for (const auto& [s, e] : {std::pair{-2.0, 0.0}, {kApex - 0.1, 0.0}, {kApex, height}, {kApex + 0.1, 0.0}, {2.0, 0.0}})
    tf.points.push_back({s, glm::dvec3(1.0), e});
  return tf;
}

Spec viewOf(Projection p) {
  Spec spec;
  spec.view.projection = p;
  spec.view.eye = {0.9, 0.7, 2.6};
  if (p == Projection::Perspective) spec.view.left = spec.view.bottom = -0.35, spec.view.right = spec.view.top = 0.35;
  spec.image.width = spec.image.height = 48;
  return spec;
}

class VisibilityPeak : public ::testing::TestWithParam<Projection> {};

TEST_P(VisibilityPeak, LiesWhereTheRayCrossesTheTentsApex) {
  const Spec spec = viewOf(GetParam());
  const Camera camera(spec.view, spec.image);
  const Volume v = linearLattice();
  BoundaryDepth d = boundaryDepth(camera, {v});
  addVisibilityPeaks(d, camera, {v}, tent(0.5));  // optical depth of the tent's rise about 0.04
  int found = 0;
  for (int j = 0; j < 48; ++j)
    for (int i = 0; i < 48; ++i) {
      const glm::dvec2 s = camera.samplePosition(i, j);
      const Ray ray = camera.rayThrough(s.x, s.y);
      const double t = (kApex - glm::dot(kGradient, ray.origin)) / glm::dot(kGradient, ray.direction);
      const glm::dvec3 p = ray.origin + t * ray.direction;
      const bool inside = std::abs(p.x) < 0.45 && std::abs(p.y) < 0.45 && std::abs(p.z) < 0.45;
      // The apex outside the box, or too near its faces to be bracketed by samples.
      if (!inside) continue;
      ++found;
      // Eight samples a cell (0.031 apart along an axis) with a parabola through the best three.
      EXPECT_NEAR(d.peakDepth.at<float>(j, i), camera.depth(p), 0.006) << i << " " << j;
      EXPECT_NEAR(d.peakFromEntry.at<float>(j, i), t - d.entryDistance.at<float>(j, i), 0.006) << i << " " << j;
    }
  EXPECT_GT(found, 200);
}

TEST_P(VisibilityPeak, IsUndefinedWhereTheLightPeaksAtTheBoundaryOrThereIsNone) {
  const Spec spec = viewOf(GetParam());
  const Camera camera(spec.view, spec.image);
  const Volume v = linearLattice();
  TransferFunctionSpec uniform;
  uniform.points = {{-2.0, glm::dvec3(1.0), 1.5}, {2.0, glm::dvec3(1.0), 1.5}};  // tau T falls from the entry on
  BoundaryDepth d = boundaryDepth(camera, {v});
  addVisibilityPeaks(d, camera, {v}, uniform);
  ASSERT_FALSE(d.peakDepth.empty());
  EXPECT_EQ(cv::countNonZero(d.peakDepth == d.peakDepth), 0);  // NaN everywhere
  EXPECT_GT(cv::countNonZero(d.entryDepth == d.entryDepth), 400);

  BoundaryDepth clear = boundaryDepth(camera, {v});
  addVisibilityPeaks(clear, camera, {v}, tent(0.0));
  EXPECT_TRUE(clear.peakDepth.empty());  // no extinction anywhere: no field
}

TEST(VisibilityPeak, IsNotComputedForSeveralLattices) {  // e.g. mirror images: no merged walk
  const Spec spec = viewOf(Projection::Orthographic);
  const Camera camera(spec.view, spec.image);
  Volume near = linearLattice(), far = linearLattice();
  far.worldFromLattice[3] = glm::dvec4(0.0, 0.0, -1.0, 1.0);
  BoundaryDepth d = boundaryDepth(camera, {far, near});
  addVisibilityPeaks(d, camera, {far, near}, tent(0.5));
  EXPECT_TRUE(d.peakDepth.empty());
}

TEST(VisibilityPeak, IsNotComputedForTetMeshes) {
  const Spec spec = viewOf(Projection::Orthographic);
  const Camera camera(spec.view, spec.image);
  Volume tet;
  tet.mesh.points = {{0, 0, 0}, {0.5, 0, 0}, {0, 0.5, 0}, {0, 0, 0.5}};
  tet.mesh.tets = {{0, 1, 2, 3}};
  tet.scalar = {0.0, 0.1, 0.2, 0.3};
  BoundaryDepth d = boundaryDepth(camera, {tet});
  addVisibilityPeaks(d, camera, {tet}, tent(0.5));
  EXPECT_TRUE(d.peakDepth.empty());
  EXPECT_TRUE(d.peakFromEntry.empty());
}

INSTANTIATE_TEST_SUITE_P(Projections, VisibilityPeak, ::testing::Values(Projection::Orthographic, Projection::Perspective));

}  // namespace
}  // namespace vkvr::harness
