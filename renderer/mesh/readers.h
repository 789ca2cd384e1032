// Grid file readers. Mesh readers return the one TetMesh type (cells split
// into positively oriented tets by mesh/tetrahedralize.h, all fields kept);
// lattice readers a RegularGrid, its samples point samples at the voxel
// centres, placed in the file's physical coordinates. Every reader throws
// InputError naming the file and the line, byte offset or XML element for
// bad input (truncation, wrong counts, indices out of range, NaN
// coordinates, unknown cell or sample types, short binary blocks).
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

// VTK XML ImageData (.vti): WholeExtent, Origin, Spacing and Direction (the
// rows of the 3x3 matrix, so that sample (i, j, k) lies at Origin +
// Direction * (i sx, j sy, k sz) for extent indices i, j, k); every piece's
// point and cell data, the encodings of the .vtu reader.
RegularGrid readVti(const std::filesystem::path& file);

// VTK XML RectilinearGrid (.vtr): per-piece <Coordinates> (three DataArrays,
// x, y, z), point and cell data, as readVti.
RegularGrid readVtr(const std::filesystem::path& file);

// NRRD, attached (.nrrd) or detached (.nhdr naming its data file): 3-D only;
// raw, gzip or ascii (text, txt) encodings; every integer type, float and
// double, either endianness; placement from space origin + space directions,
// or spacings (with axis mins as the origin where given); line skip and byte
// skip. One field, "scalar".
RegularGrid readNrrd(const std::filesystem::path& file);

// NIfTI-1 single file (.nii, or gzip-compressed .nii.gz, detected by its
// bytes): byte order from sizeof_hdr; the sform where sform_code > 0, else the
// qform where qform_code > 0, else pixdim scaling; scl_slope/scl_inter where
// the slope is non-zero; 3-D, or 4-D and up with one volume. One field,
// "scalar".
RegularGrid readNifti(const std::filesystem::path& file);

// SLC (VTK's vtkSLCReader): 8-bit samples, raw or run-length encoded
// slices, spacing from the header, origin 0. One field, "scalar".
RegularGrid readSlc(const std::filesystem::path& file);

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

// Dispatches on grid.format ("vtk", "vtu", "vti", "vtr", "nrrd", "nifti",
// "slc", "off", "ucd", "plot3d").
GridData readGrid(const GridSpec& grid);
// readGrid, a lattice split into tets.
TetMesh readMesh(const GridSpec& grid);

}  // namespace vkvr
