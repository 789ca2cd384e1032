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

// A tet is degenerate when 6|volume| <= kDegenerateRelativeVolume * h^3, h the
// largest extent of its source cell's bounding box. Float32 coordinates carry
// a relative error near 6e-8, so a tolerance far below that only catches
// volumes that are zero up to rounding.
inline constexpr double kDegenerateRelativeVolume = 1e-12;

// How cells are split: a cone from the cell's vertex with the smallest global
// id over the cell's faces that do not contain it, each quad face cut along
// its diagonal through its smallest global id. The faces through the apex are
// then cut through the apex too (it is their smallest id), so the split is a
// valid triangulation of a convex cell and agrees with every neighbour on
// each shared face. Tets per cell: hexahedron and voxel 6, wedge 3,
// pyramid 2, tetra 1.
//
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

// The same, also appending to tetSourceCell the cell index (i fastest over the
// (ni-1) x (nj-1) x (nk-1) cells) that each new tet came from, so that cell
// data can follow the split.
void appendStructuredGridAsTets(std::array<int, 3> dims, const std::vector<glm::dvec3>& points,
                                std::span<const int32_t> blank,
                                std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag,
                                std::vector<int64_t>& tetSourceCell);

// A cell field read per source cell, as per-tet values: tet t gets the
// values of cell tetSourceCell[t].
MeshField cellFieldPerTet(const MeshField& perCell, std::span<const int64_t> tetSourceCell);

// Number of vertices of a cell type (4, 8, 8, 6, 5).
int cellVertexCount(CellType type);
// VTK's name of a cell type ("tetra", "voxel", "hexahedron", "wedge", "pyramid").
const char* cellTypeName(CellType type);

}  // namespace vkvr
