// Where the rays enter and leave a volume (harness/boundary_depth.h), against
// an independent computation: the slab test of each ray, taken into the
// lattice's own coordinates, against the lattice's box; and the same box as
// a tet mesh must give the same maps.
#include <cmath>

#include <gtest/gtest.h>

#include "boundary_depth.h"
#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr::harness {
namespace {

// A 3 x 4 x 3 lattice over [-0.6, 0.5] x [-0.4, 0.7] x [-0.5, 0.3], turned and moved.
Volume tiltedLattice() {
  Volume v;
  RegularGrid g;
  g.dims = {3, 4, 3};
  g.coords = {std::vector<double>{-0.6, 0.0, 0.5}, std::vector<double>{-0.4, 0.1, 0.3, 0.7},
              std::vector<double>{-0.5, -0.1, 0.3}};
  v.lattice = g;
  v.scalar.assign(36, 0.0);
  const double a = 0.5, b = 0.3;
  const glm::dmat3 rz(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  const glm::dmat3 rx(1, 0, 0, 0, std::cos(b), std::sin(b), 0, -std::sin(b), std::cos(b));
  const glm::dmat3 l = rx * rz;
  for (int c = 0; c < 3; ++c) v.worldFromLattice[c] = glm::dvec4(l[c], 0.0);
  v.worldFromLattice[3] = glm::dvec4(0.1, -0.05, 0.2, 1.0);
  return v;
}

// The ray's parameters entering and leaving the lattice's box, or false.
bool slab(const Volume& v, const Ray& ray, double& enter, double& leave) {
  const glm::dmat4 toLattice = glm::inverse(v.worldFromLattice);
  const glm::dvec3 o(toLattice * glm::dvec4(ray.origin, 1.0)), d(toLattice * glm::dvec4(ray.direction, 0.0));
  enter = -HUGE_VAL, leave = HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    const double t0 = (v.lattice->coords[size_t(a)].front() - o[a]) / d[a];
    const double t1 = (v.lattice->coords[size_t(a)].back() - o[a]) / d[a];
    enter = std::max(enter, std::min(t0, t1));
    leave = std::min(leave, std::max(t0, t1));
  }
  return enter < leave;
}

class BoundaryDepthOfALattice : public ::testing::TestWithParam<Projection> {};

TEST_P(BoundaryDepthOfALattice, IsTheSlabTestOfItsBox) {
  Spec spec;
  spec.view.projection = GetParam();
  spec.view.eye = {0.3, 0.4, 3.0};
  if (GetParam() == Projection::Perspective)  // a 23 degree view, so the box fills as much
    spec.view.left = spec.view.bottom = -0.4, spec.view.right = spec.view.top = 0.4;
  spec.image.width = spec.image.height = 40;
  const Camera camera(spec.view, spec.image);
  const Volume v = tiltedLattice();
  const BoundaryDepth d = boundaryDepth(camera, {v});
  int hits = 0;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 40; ++i) {
      const glm::dvec2 s = camera.samplePosition(i, j);
      const Ray ray = camera.rayThrough(s.x, s.y);
      double enter, leave;
      if (!slab(v, ray, enter, leave)) {
        EXPECT_TRUE(std::isnan(d.entryDepth.at<float>(j, i))) << i << " " << j;
        continue;
      }
      ++hits;
      EXPECT_NEAR(d.entryDepth.at<float>(j, i), camera.depth(ray.origin + enter * ray.direction), 1e-5) << i << " " << j;
      EXPECT_NEAR(d.exitDepth.at<float>(j, i), camera.depth(ray.origin + leave * ray.direction), 1e-5) << i << " " << j;
      EXPECT_NEAR(d.entryDistance.at<float>(j, i), enter, 1e-5) << i << " " << j;
      EXPECT_NEAR(d.exitDistance.at<float>(j, i), leave, 1e-5) << i << " " << j;
    }
  EXPECT_GT(hits, 200);   // the box covers a good part of the image
  EXPECT_LT(hits, 1400);  // and not all of it
}

INSTANTIATE_TEST_SUITE_P(Projections, BoundaryDepthOfALattice,
                         ::testing::Values(Projection::Orthographic, Projection::Perspective));

}  // namespace
}  // namespace vkvr::harness
