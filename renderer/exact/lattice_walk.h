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
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"

namespace vkvr {

struct LatticeSegment {
  double tFront = 0.0, tBack = 0.0;  // ray parameters, tFront < tBack
  glm::ivec3 cell{0};                 // the cell (i, j, k): between samples i and i + 1 along x, ...
  glm::dvec3 entry{0.0}, exit{0.0};   // cell coordinates in [0, 1]^3 at tFront and tBack
};

class LatticeWalker {
 public:
  explicit LatticeWalker(const Volume& volume);  // volume.trilinear()

  // The state of one ray's walk.
  struct Walk {
    glm::dvec3 origin{0.0}, direction{0.0}, inverseDirection{0.0};  // in lattice coordinates
    glm::ivec3 cell{0}, step{0};
    glm::dvec3 tNext{0.0};  // the ray parameter of the next wall along each axis (inf if none)
    double t = 0.0, tEnd = 0.0;
    int onWall = 0;  // bit a: the current front lies on a wall of axis a
  };

  // Starts the walk along ray; false if it crosses no cell within [tMin, tMax].
  bool start(const Ray& ray, Walk& walk) const;
  // The next cell crossed; false once the ray has left the lattice or passed tMax.
  bool next(Walk& walk, LatticeSegment& out) const;

  const RegularGrid& grid() const { return grid_; }

 private:
  double wall(const Walk& w, int axis, int index) const {
    return (coords_[axis][size_t(index)] - w.origin[axis]) * w.inverseDirection[axis];
  }
  double cellCoordinate(const Walk& w, int axis, double t) const;

  const RegularGrid& grid_;
  const std::vector<double>* coords_;  // grid_.coords
  glm::dmat3 latticeFromWorldLinear_;
  glm::dvec3 worldOrigin_;  // world position of lattice coordinates (0, 0, 0)
};

}  // namespace vkvr
