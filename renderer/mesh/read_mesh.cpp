#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {

TetMesh toTetMesh(GridData data) {
  if (RegularGrid* grid = std::get_if<RegularGrid>(&data)) return tetrahedralize(*grid);
  return std::move(std::get<TetMesh>(data));
}

GridData readGrid(const GridSpec& grid) {
  if (grid.format == "vtk") return readVtkLegacy(grid.path);
  if (grid.format == "vtu") return readVtu(grid.path);
  if (grid.format == "vti") return readVti(grid.path);
  if (grid.format == "vtr") return readVtr(grid.path);
  if (grid.format == "nrrd") return readNrrd(grid.path);
  if (grid.format == "nifti") return readNifti(grid.path);
  if (grid.format == "slc") return readSlc(grid.path);
  if (grid.format == "off") return readOff(grid.path);
  if (grid.format == "ucd") return readUcd(grid.path);
  if (grid.format == "plot3d") return readPlot3d(grid.path, grid.solution_path, grid.reader_options);
  throw InputError(grid.path.string(), "", "unknown mesh format '" + grid.format +
                                               "' (expected vtk, vtu, vti, vtr, nrrd, nifti, slc, off, ucd or plot3d)");
}

TetMesh readMesh(const GridSpec& grid) { return toTetMesh(readGrid(grid)); }

}  // namespace vkvr
