// A regular (image data) or rectilinear lattice of point samples, kept as a
// lattice rather than split into tetrahedra, so that a renderer can
// interpolate it trilinearly (the paper's "intra-cell interpolation").
//
// Sample (i, j, k) lies at lattice coordinates (x[i], y[j], z[k]), each axis
// strictly increasing, and in the file's physical space at
//     origin + axes * (x[i], y[j], z[k]).
// axes holds the file's orientation (VTK ImageData Direction, NRRD space
// directions, a NIfTI s- or q-form) and the spacing lives in the coordinates,
// so axes need not be orthonormal, only invertible. Values are point samples
// at the voxel centres; the cells span between neighbouring samples.
//
// Contract for the rest of vkvr: fields may be added, never renamed.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/mesh_field.h"

namespace vkvr {

struct RegularGrid {
  std::array<int, 3> dims{0, 0, 0};             // samples per axis, each >= 2
  std::array<std::vector<double>, 3> coords;    // per axis, size dims[a], strictly increasing
  glm::dvec3 origin{0.0};
  glm::dmat3 axes{1.0};                          // columns: the file-space direction of each index axis
  bool rectilinear = false;                      // coordinates listed by the file, not origin + i * spacing
  std::string sampleType;                        // as stored: "uint8", "int16", "float32", "float64", ...
  // Vertex fields: one value per sample (times components), i fastest, then j,
  // then k. Cell fields: one per cell, (dims - 1) per axis, i fastest.
  std::vector<MeshField> fields;
  MeshDiagnostics diagnostics;

  int64_t pointCount() const { return int64_t(dims[0]) * dims[1] * dims[2]; }
  int64_t cellCount() const { return int64_t(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1); }
  glm::dvec3 latticePoint(int i, int j, int k) const {
    return {coords[0][size_t(i)], coords[1][size_t(j)], coords[2][size_t(k)]};
  }
  // File-space position of sample (i, j, k).
  glm::dvec3 point(int i, int j, int k) const { return origin + axes * latticePoint(i, j, k); }
  const MeshField* findField(const std::string& name) const;
};

// The axis coordinates of an equally spaced axis: origin 0, n samples,
// spacing h != 0. A negative spacing is folded into the axis direction by
// the caller (see latticeAxis).
std::vector<double> equallySpaced(int n, double h);

// Sets axis a of grid from the file's coordinates along it (equally spaced or
// listed), making them increasing: a decreasing axis is reversed by negating
// both the coordinates and axes' column a. Throws InputError (file, where)
// unless the coordinates are finite and strictly monotonic.
void setLatticeAxis(RegularGrid& grid, int a, std::vector<double> coords, const std::string& file,
                    const std::string& where);

// Sets an equally spaced lattice (grid.dims already set) from the file's
// physical step along each index axis (the columns of step, spacing times
// direction: an ImageData Direction scaled by Spacing, NRRD space directions,
// a NIfTI s- or q-form) and the position of sample (0, 0, 0). Throws
// InputError (file, where) for a zero or non-finite step or origin.
void setEquallySpaced(RegularGrid& grid, const glm::dmat3& step, const glm::dvec3& origin, const std::string& file,
                      const std::string& where);

// Checks dimensions alone (each >= 2, total within 32-bit indices), so that
// a reader can refuse them, naming where the file gives them (where), before
// it allocates anything for them.
void checkDimensions(const std::array<int, 3>& dims, const std::string& file, const std::string& where);

// Checks dims (each >= 2, total within 32-bit indices), axes (finite,
// invertible) and that every field has one value per sample or per cell.
void validateGrid(const RegularGrid& grid, const std::string& file);

struct TetMesh;

// The conforming split of every cell into six tetrahedra (as for any
// structured grid, mesh/tetrahedralize.h), points in file space, cell fields
// following their tets: the lattice under linear interpolation.
TetMesh tetrahedralize(const RegularGrid& grid);

}  // namespace vkvr
