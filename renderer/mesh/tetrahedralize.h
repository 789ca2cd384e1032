// Splitting cells into tetrahedra so that a conforming mesh stays conforming:
// every quadrilateral face is cut along the diagonal through its smallest
// global vertex index, which both cells sharing the face agree on
// (Dompierre, Labbé, Vallet, Camarero 1999, "How to subdivide pyramids,
// prisms and hexahedra into tetrahedra"). Structured grids use the same rule.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tet_mesh.h"

namespace vkvr {

// Cell types with VTK's numbering and vertex order (VTK_TETRA = 10, ...).
enum class CellType : int { Tetra = 10, Voxel = 11, Hexahedron = 12, Wedge = 13, Pyramid = 14 };

// Appends the tets of one cell (vertex ids in VTK order) to tets, positively
// oriented. Degenerate tets (|volume| <= relTol * scale^3) are dropped and
// counted in diag; inverted ones are reoriented and counted. Returns the
// number of tets appended.
int appendCellAsTets(CellType type, std::span<const int32_t> ids, const std::vector<glm::dvec3>& points,
                     std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag);

// A curvilinear (i fastest) ni x nj x nk grid split into tets. blank (size
// ni*nj*nk, may be empty) excludes cells with any blanked corner.
void appendStructuredGridAsTets(std::array<int, 3> dims, const std::vector<glm::dvec3>& points,
                                std::span<const int32_t> blank,
                                std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag);

}  // namespace vkvr
