// The lattice DDA against the geometry computed here: on rectilinear lattices
// under random affine placements, the segments tile the ray's stretch inside
// the lattice's box (found by slab clipping here), each lies in its cell (its
// midpoint's lattice coordinates, by inverting the placement here), its
// entry and exit are the ray's cell coordinates there, and their number is
// one more than the walls crossed (every plane x = c_i met inside the box).
// Constructed rays along walls, through lattice points, in a boundary
// plane, from inside the lattice and past near/far planes check the tie rules.
#include "exact/lattice_walk.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <random>
#include <vector>

namespace vkvr {
namespace {

Volume latticeVolume(const std::array<std::vector<double>, 3>& coords, const glm::dmat4& placement) {
  RegularGrid g;
  for (int a = 0; a < 3; ++a) {
    g.dims[size_t(a)] = int(coords[size_t(a)].size());
    g.coords[size_t(a)] = coords[size_t(a)];
  }
  g.rectilinear = true;
  Volume v;
  v.lattice = g;
  v.worldFromLattice = placement;
  v.scalar.assign(size_t(g.pointCount()), 0.0);
  return v;
}

std::vector<LatticeSegment> walkAll(const LatticeWalker& walker, const Ray& ray) {
  std::vector<LatticeSegment> out;
  LatticeWalker::Walk w;
  if (!walker.start(ray, w)) return out;
  LatticeSegment s;
  while (walker.next(w, s)) {
    walker.locate(w, s);
    out.push_back(s);
  }
  return out;
}

std::vector<double> randomAxis(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0.2, 1.5);
  std::vector<double> c = {-0.7};
  for (int i = 1; i < n; ++i) c.push_back(c.back() + u(rng));
  return c;
}

TEST(LatticeWalk, SegmentsTileTheRayInsideTheBoxAndLieInTheirCells) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  int rays = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const std::array<std::vector<double>, 3> coords = {randomAxis(rng, 5), randomAxis(rng, 4), randomAxis(rng, 6)};
    glm::dmat4 m = glm::rotate(glm::dmat4(1), 2 * u(rng), glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + 0.01));
    m = glm::scale(m, glm::dvec3(1 + 0.5 * u(rng), 1 + 0.5 * u(rng), 1 + 0.5 * u(rng)));
    m[1][0] += 0.3 * u(rng);  // shear: axes need not be orthogonal
    m[3] = glm::dvec4(u(rng), u(rng), u(rng), 1);
    const Volume v = latticeVolume(coords, m);
    const LatticeWalker walker(v, {});
    const glm::dmat4 inv = glm::inverse(m);
    for (int r = 0; r < 50; ++r) {
      Ray ray;
      ray.origin = 8.0 * glm::dvec3(u(rng), u(rng), u(rng));
      // Aimed at a point of the lattice's box (most rays meet it).
      glm::dvec3 target;
      for (int a = 0; a < 3; ++a)
        target[a] = coords[size_t(a)].front() + (0.5 + 0.6 * u(rng)) * (coords[size_t(a)].back() - coords[size_t(a)].front());
      ray.direction = glm::normalize(glm::dvec3(m * glm::dvec4(target, 1)) - ray.origin);
      ray.tMin = r % 3 == 0 ? 6 + 4 * u(rng) : -100;
      ray.tMax = r % 5 == 0 ? 10 + 4 * u(rng) : 100;
      // The box in lattice coordinates, by slab clipping.
      const glm::dvec3 o = glm::dvec3(inv * glm::dvec4(ray.origin, 1)), d = glm::dvec3(inv * glm::dvec4(ray.direction, 0));
      double lo = ray.tMin, hi = ray.tMax;
      for (int a = 0; a < 3; ++a) {
        const double t0 = (coords[size_t(a)].front() - o[a]) / d[a], t1 = (coords[size_t(a)].back() - o[a]) / d[a];
        lo = std::max(lo, std::min(t0, t1));
        hi = std::min(hi, std::max(t0, t1));
      }
      const std::vector<LatticeSegment> segs = walkAll(walker, ray);
      if (!(lo < hi)) {
        EXPECT_TRUE(segs.empty());
        continue;
      }
      ++rays;
      ASSERT_FALSE(segs.empty());
      EXPECT_NEAR(segs.front().tFront, lo, 1e-12 * (1 + std::fabs(lo)));
      EXPECT_NEAR(segs.back().tBack, hi, 1e-12 * (1 + std::fabs(hi)));
      int walls = 0;
      for (int a = 0; a < 3; ++a)
        for (double c : coords[size_t(a)]) {
          const double t = (c - o[a]) / d[a];
          if (t > lo + 1e-12 && t < hi - 1e-12) ++walls;
        }
      EXPECT_EQ(int(segs.size()), walls + 1);
      for (size_t i = 0; i < segs.size(); ++i) {
        const LatticeSegment& s = segs[i];
        EXPECT_LT(s.tFront, s.tBack);
        if (i > 0) {
          EXPECT_EQ(s.tFront, segs[i - 1].tBack);
          const glm::ivec3 step = s.cell - segs[i - 1].cell;
          EXPECT_EQ(std::abs(step.x) + std::abs(step.y) + std::abs(step.z), 1);
        }
        for (double t : {s.tFront, 0.5 * (s.tFront + s.tBack), s.tBack}) {
          const glm::dvec3 q = o + t * d;
          for (int a = 0; a < 3; ++a) {
            const double c0 = coords[size_t(a)][size_t(s.cell[a])], c1 = coords[size_t(a)][size_t(s.cell[a]) + 1];
            const double local = (q[a] - c0) / (c1 - c0);
            EXPECT_GE(local, -1e-9);
            EXPECT_LE(local, 1 + 1e-9);
            if (t == s.tFront) {
              EXPECT_NEAR(s.entry[a], local, 1e-9);
            }
            if (t == s.tBack) {
              EXPECT_NEAR(s.exit[a], local, 1e-9);
            }
          }
        }
      }
    }
  }
  EXPECT_GT(rays, 1000);  // most of the 2000 rays meet the lattice
}

// Unit cubes on [0, 4]^3, placed by the identity, so lattice coordinates are
// world coordinates and rays along axes are exact.
Volume unitCubes() {
  const std::vector<double> c = {0, 1, 2, 3, 4};
  return latticeVolume({c, c, c}, glm::dmat4(1));
}

Ray ray(glm::dvec3 o, glm::dvec3 d, double tMin = -100, double tMax = 100) {
  Ray r;
  r.origin = o;
  r.direction = glm::normalize(d);
  r.tMin = tMin;
  r.tMax = tMax;
  return r;
}

TEST(LatticeWalk, RayAlongAWallWalksTheCellsAboveItAndBelowTheLastWall) {
  const Volume v = unitCubes();
  const LatticeWalker walker(v, {});
  // Along x, on the wall y = 2 and the edge z = 1: the cells above (j = 2, k = 1).
  std::vector<LatticeSegment> segs = walkAll(walker, ray({-1, 2, 1}, {1, 0, 0}));
  ASSERT_EQ(segs.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(segs[size_t(i)].cell, glm::ivec3(i, 2, 1));
    EXPECT_EQ(segs[size_t(i)].entry, glm::dvec3(0, 0, 0));
    EXPECT_EQ(segs[size_t(i)].exit, glm::dvec3(1, 0, 0));
    EXPECT_EQ(segs[size_t(i)].tBack - segs[size_t(i)].tFront, 1.0);
  }
  // In the boundary planes y = 4, z = 0: inside, in the last cell along y.
  segs = walkAll(walker, ray({5, 4, 0}, {-1, 0, 0}));
  ASSERT_EQ(segs.size(), 4u);
  EXPECT_EQ(segs[0].cell, glm::ivec3(3, 3, 0));
  EXPECT_EQ(segs[0].entry, glm::dvec3(1, 1, 0));
  EXPECT_EQ(segs[3].cell, glm::ivec3(0, 3, 0));
  // Just outside the boundary plane: nothing.
  EXPECT_TRUE(walkAll(walker, ray({5, 4 + 1e-12, 0}, {-1, 0, 0})).empty());
}

TEST(LatticeWalk, RayThroughLatticePointsCrossesTheirWallsTogether) {
  const Volume v = unitCubes();
  const LatticeWalker walker(v, {});
  // The main diagonal meets every lattice point (i, i, i): one cell per step,
  // each entered at its (0,0,0) corner and left at its (1,1,1) corner.
  const std::vector<LatticeSegment> segs = walkAll(walker, ray({-1, -1, -1}, {1, 1, 1}));
  ASSERT_EQ(segs.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(segs[size_t(i)].cell, glm::ivec3(i));
    EXPECT_EQ(segs[size_t(i)].entry, glm::dvec3(0.0));
    EXPECT_EQ(segs[size_t(i)].exit, glm::dvec3(1.0));
    EXPECT_NEAR(segs[size_t(i)].tBack - segs[size_t(i)].tFront, std::sqrt(3.0), 1e-14);
  }
  // Backwards along a face diagonal in the plane z = 3.
  const std::vector<LatticeSegment> back = walkAll(walker, ray({4, 4, 3}, {-1, -1, 0}));
  ASSERT_EQ(back.size(), 4u);
  EXPECT_EQ(back[0].cell, glm::ivec3(3, 3, 3));
  EXPECT_EQ(back[0].entry, glm::dvec3(1, 1, 0));
  EXPECT_EQ(back[0].exit, glm::dvec3(0, 0, 0));
}

TEST(LatticeWalk, StartsInsideAndStopsAtTheDepthRange) {
  const Volume v = unitCubes();
  const LatticeWalker walker(v, {});
  // The eye at (1.5, 2.5, 0.25) inside cell (1, 2, 0), tMin = 0.
  std::vector<LatticeSegment> segs = walkAll(walker, ray({1.5, 2.5, 0.25}, {0, 0, 1}, 0.0, 100));
  ASSERT_EQ(segs.size(), 4u);
  EXPECT_EQ(segs[0].cell, glm::ivec3(1, 2, 0));
  EXPECT_EQ(segs[0].tFront, 0.0);
  EXPECT_EQ(segs[0].entry, glm::dvec3(0.5, 0.5, 0.25));
  // A near plane exactly on a wall starts in the cell after it; a far plane
  // inside a cell ends the walk there.
  segs = walkAll(walker, ray({0.5, 0.5, -1}, {0, 0, 1}, 3.0, 4.5));
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_EQ(segs[0].cell, glm::ivec3(0, 0, 2));
  EXPECT_EQ(segs[0].entry.z, 0.0);
  EXPECT_EQ(segs[1].cell, glm::ivec3(0, 0, 3));
  EXPECT_EQ(segs[1].tBack, 4.5);
  EXPECT_EQ(segs[1].exit.z, 0.5);
  // Outside [tMin, tMax] entirely: nothing.
  EXPECT_TRUE(walkAll(walker, ray({0.5, 0.5, -1}, {0, 0, 1}, 10, 20)).empty());
}

// Skipping bricks of clear cells changes nothing but the cells it skips:
// on random lattices, placements, rays and clear masks (random cells, and
// whole clear regions, so that bricks are skipped), the cells the skipping
// walk yields are exactly the cells of the plain walk that are not in a
// clear brick, with the same parameters and cell coordinates, bit for bit.
TEST(LatticeWalk, SkippingClearBricksYieldsThePlainWalksOtherCells) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int64_t skipped = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const std::array<std::vector<double>, 3> coords = {randomAxis(rng, 14), randomAxis(rng, 11), randomAxis(rng, 17)};
    glm::dmat4 m = glm::rotate(glm::dmat4(1), 2 * u(rng), glm::normalize(glm::dvec3(u(rng), u(rng), u(rng)) + 0.01));
    const Volume v = latticeVolume(coords, m);
    const int nx = 13, ny = 10, nz = 16;
    std::vector<uint8_t> clear(size_t(nx * ny * nz));
    const glm::dvec3 centre(6 + 3 * u(rng), 5 + 2 * u(rng), 8 + 4 * u(rng));
    for (int k = 0, c = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i, ++c)
          clear[size_t(c)] = glm::length(glm::dvec3(i, j, k) - centre) > 4 || (trial % 2 && u(rng) > 0.9);
    const LatticeWalker plain(v, {}), skipping(v, clear);
    for (int r = 0; r < 60; ++r) {
      Ray ray;
      ray.origin = 30.0 * glm::dvec3(u(rng), u(rng), u(rng));
      glm::dvec3 target;
      for (int a = 0; a < 3; ++a)
        target[a] = coords[size_t(a)].front() + (0.5 + 0.5 * u(rng)) * (coords[size_t(a)].back() - coords[size_t(a)].front());
      if (r % 4 == 0) target[r % 3] = ray.origin[r % 3];  // some rays lie in a plane of constant coordinate
      ray.direction = glm::normalize(glm::dvec3(m * glm::dvec4(target, 1)) - ray.origin);
      ray.tMin = r % 3 == 0 ? 20 + 10 * u(rng) : -100;
      ray.tMax = 200;
      std::vector<LatticeSegment> want;
      for (const LatticeSegment& s : walkAll(plain, ray)) {
        const int bi = s.cell.x / LatticeWalker::kBrick, bj = s.cell.y / LatticeWalker::kBrick,
                  bk = s.cell.z / LatticeWalker::kBrick;
        bool brickClear = true;
        for (int k = bk * 4; k < std::min(nz, bk * 4 + 4); ++k)
          for (int j = bj * 4; j < std::min(ny, bj * 4 + 4); ++j)
            for (int i = bi * 4; i < std::min(nx, bi * 4 + 4); ++i) brickClear = brickClear && clear[size_t(i + nx * (j + ny * k))];
        if (!brickClear) want.push_back(s);
      }
      LatticeWalker::Walk w;
      std::vector<LatticeSegment> got;
      if (skipping.start(ray, w)) {
        LatticeSegment s;
        while (skipping.next(w, s)) {
          skipping.locate(w, s);
          got.push_back(s);
        }
        skipped += w.bricksSkipped;
      }
      ASSERT_EQ(got.size(), want.size()) << "trial " << trial << " ray " << r;
      for (size_t i = 0; i < got.size(); ++i) {
        EXPECT_EQ(got[i].cell, want[i].cell);
        EXPECT_EQ(got[i].index, want[i].index);
        EXPECT_EQ(got[i].tFront, want[i].tFront);
        EXPECT_EQ(got[i].tBack, want[i].tBack);
        EXPECT_EQ(got[i].entry, want[i].entry);
        EXPECT_EQ(got[i].exit, want[i].exit);
      }
    }
  }
  EXPECT_GT(skipped, 1000);
}

}  // namespace
}  // namespace vkvr
