// Mesh file readers. Each returns the one TetMesh type (cells split into
// positively oriented tets by mesh/tetrahedralize.h, all fields kept) and
// throws InputError naming the file and the line or byte offset for bad
// input (truncation, wrong counts, indices out of range, NaN coordinates,
// unknown cell types, short binary blocks).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <variant>

#include "mesh/regular_grid.h"
#include "mesh/tet_mesh.h"

namespace vkvr {

// What a grid file holds: a lattice (regular or rectilinear: kept as such, so
// that it can be interpolated trilinearly) or cells split into tets.
using GridData = std::variant<TetMesh, RegularGrid>;

// A lattice split into tets (tetrahedralize); a mesh as it is.
TetMesh toTetMesh(GridData data);

// VTK legacy: UNSTRUCTURED_GRID and STRUCTURED_GRID (tets), STRUCTURED_POINTS
// and RECTILINEAR_GRID (lattices), ASCII and BINARY (big-endian), classic and
// 5.x OFFSETS/CONNECTIVITY cells; every POINT_DATA/CELL_DATA attribute
// (SCALARS, VECTORS, FIELD arrays, ...) becomes a field. Non-volume cells
// (vertices, lines, triangles, quads) are skipped and counted; a file without
// volume cells is an error.
GridData readVtkLegacy(const std::filesystem::path& file);

// VTK XML UnstructuredGrid (.vtu): ascii, base64 binary, appended raw;
// zlib-compressed blocks.
TetMesh readVtu(const std::filesystem::path& file);

// Tetrahedral OFF of the classic benchmark data: vertex and tet counts, then
// "x y z scalar" per vertex, then four indices per tet. Field name "scalar".
TetMesh readOff(const std::filesystem::path& file);

// AVS UCD ASCII (.inp): nodes, cells (tet, hex, prism, pyr; pt, line, tri,
// quad skipped), node/cell data. Node and cell ids are labels (any order).
TetMesh readUcd(const std::filesystem::path& file);

// PLOT3D grid (xyz) and optional solution (q) files: single or multiple
// grids, with or without iblank (blanked points' cells excluded), with or
// without Fortran record markers, byte order detected. options:
// "iblank" = auto|yes|no, "multigrid" = auto|yes|no, "gamma" (default 1.4).
// Fields: density, momentum (3 comp.), energy, and the derived quantities of
// mesh/derived_fields.h.
TetMesh readPlot3d(const std::filesystem::path& xyzFile, const std::filesystem::path& qFile,
                   const std::map<std::string, std::string>& options);

// Dispatches on grid.format ("vtk", "vtu", "off", "ucd", "plot3d").
GridData readGrid(const GridSpec& grid);
// readGrid, a lattice split into tets.
TetMesh readMesh(const GridSpec& grid);

}  // namespace vkvr
