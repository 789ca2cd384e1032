// Where a ray runs through a lattice kept for trilinear interpolation: every
// cell it crosses within [tMin, tMax], front to back, with the segment's ray
// parameters and its entry and exit in the cell's own coordinates. No
// hexahedron split: a 3-D DDA (Amanatides & Woo 1987) in lattice coordinates.
//
// The ray is carried into lattice coordinates by the inverse of
// Volume::worldFromLattice (affine, so it stays a line and t stays the world
// parameter); there the cells are boxes between consecutive per-axis
// coordinates (rectilinear spacing included). Along axis a the ray meets the
// wall at coordinate c_i at w_a(i) = (c_i - o_a) / d_a; every decision is
// taken on these numbers, each computed by one formula wherever it is used,
// so walls are crossed in order and none twice:
//   - the lattice is a closed box: a ray in one of its boundary planes is
//     inside (like a ray along a tet face in ray_walk.h);
//   - a ray lying in a wall (d_a = 0 exactly, o_a = c_i) walks the cells
//     above it (below it on the last wall); trilinear data agree on the wall,
//     and for cell data this is the "continuous from above" rule;
//   - walls met at the same t (the ray through an edge or a lattice point)
//     are crossed together, so no cell is entered for a zero length;
//   - the cell coordinate of the crossed wall is exactly 0 or 1 at a segment
//     end; the others are clamped to [0, 1].
// Empty space: given the cells that add nothing to a ray (clear), the walk
// steps over whole bricks of kBrick^3 clear cells at once: from a cell in
// such a brick it goes to the brick's exit wall (the nearest of its three
// walls ahead) and, along the other axes, to the cell holding that point
// (the last wall at or before it), the same cell a cell-by-cell walk
// reaches there, decided on the same wall parameters.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"

namespace vkvr {

struct LatticeSegment {
  double tFront = 0.0, tBack = 0.0;  // ray parameters, tFront < tBack
  glm::ivec3 cell{0};                 // the cell (i, j, k): between samples i and i + 1 along x, ...
  int64_t index = 0;                  // i + (nx - 1) (j + (ny - 1) k), the cell's index in per-cell arrays
  int entryWalls = 0, exitWalls = 0;  // bit a: that end lies on a wall of axis a
  // Cell coordinates in [0, 1]^3 at tFront and tBack, set by
  // LatticeWalker::locate (only for the cells that are integrated).
  glm::dvec3 entry{0.0}, exit{0.0};
};

class LatticeWalker {
 public:
  static constexpr int kBrick = 4;  // cells per brick side, for stepping over clear space

  // volume.trilinear(); clear: per cell (LatticeSegment::index), whether it
  // adds nothing to any ray (or empty: none is skipped).
  LatticeWalker(const Volume& volume, const std::vector<uint8_t>& clear);

  // The state of one ray's walk.
  struct Walk {
    glm::dvec3 origin{0.0}, direction{0.0}, inverseDirection{0.0};  // in lattice coordinates
    glm::ivec3 cell{0}, step{0};
    int64_t index = 0;      // of cell
    glm::ivec3 next{0};     // the index of the next wall along each axis
    glm::dvec3 tNext{0.0};  // the ray parameter of that wall (inf if none)
    double t = 0.0, tEnd = 0.0;
    int onWall = 0;  // bit a: the current front lies on a wall of axis a
    int64_t bricksSkipped = 0;
  };

  // Starts the walk along ray; false if it crosses no cell within [tMin, tMax].
  bool start(const Ray& ray, Walk& walk) const;
  // The next cell crossed; false once the ray has left the lattice or passed tMax.
  bool next(Walk& walk, LatticeSegment& out) const {
    while (walk.t < walk.tEnd) {
      if (!clearBricks_.empty() && clearBricks_[size_t(brickOf(walk.cell))]) {
        skipBrick(walk);
        continue;
      }
      const double t1 = std::min(std::min(std::min(walk.tNext.x, walk.tNext.y), walk.tNext.z), walk.tEnd);
      out.tFront = walk.t;
      out.tBack = t1;
      out.cell = walk.cell;
      out.index = walk.index;
      out.entryWalls = walk.onWall;
      int leaving = 0;  // axes whose wall is crossed at t1
      for (int a = 0; a < 3; ++a) {
        if (walk.tNext[a] != t1) continue;
        leaving |= 1 << a;
        walk.cell[a] += walk.step[a];
        walk.index += walk.step[a] * cellStride_[size_t(a)];
        walk.next[a] += walk.step[a];
        if (walk.cell[a] < 0 || walk.cell[a] >= cells_[size_t(a)]) {
          walk.tEnd = t1;  // left the lattice
          walk.tNext[a] = std::numeric_limits<double>::infinity();
        } else {
          walk.tNext[a] = wall(walk, a, walk.next[a]);
        }
      }
      out.exitWalls = leaving;
      walk.onWall = leaving;
      const bool positive = t1 > walk.t;
      walk.t = t1;
      if (positive) return true;
    }
    return false;
  }
  // Sets segment.entry and segment.exit.
  void locate(const Walk& walk, LatticeSegment& segment) const;

  const RegularGrid& grid() const { return grid_; }

 private:
  double wall(const Walk& w, int axis, int index) const {
    return (coords_[axis][size_t(index)] - w.origin[axis]) * w.inverseDirection[axis];
  }
  double cellCoordinate(const Walk& w, int axis, int cell, double t) const;
  int64_t brickOf(const glm::ivec3& cell) const {
    return cell.x / kBrick + bricks_[0] * (cell.y / kBrick + bricks_[1] * int64_t(cell.z / kBrick));
  }
  void skipBrick(Walk& walk) const;

  const RegularGrid& grid_;
  const std::vector<double>* coords_;  // grid_.coords
  std::array<std::vector<double>, 3> inverseSpacing_;  // 1 / (c_{i+1} - c_i) per axis
  glm::dmat3 latticeFromWorldLinear_;
  glm::dvec3 worldOrigin_;                // world position of lattice coordinates (0, 0, 0)
  std::array<int64_t, 3> cellStride_;     // index steps of one cell along each axis
  std::array<int, 3> cells_;              // cells per axis
  std::array<int64_t, 3> bricks_;         // bricks per axis
  std::vector<uint8_t> clearBricks_;      // per brick: all its cells clear (empty: no skipping)
};

}  // namespace vkvr
