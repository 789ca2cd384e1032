#include "mesh/regular_grid.h"

#include <cmath>
#include <limits>

#include "mesh/tet_mesh.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {

const MeshField* RegularGrid::findField(const std::string& name) const {
  for (const MeshField& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

std::vector<double> equallySpaced(int n, double h) {
  std::vector<double> c(size_t(std::max(n, 0)));
  for (size_t i = 0; i < c.size(); ++i) c[i] = double(i) * h;
  return c;
}

void setLatticeAxis(RegularGrid& grid, int a, std::vector<double> coords, const std::string& file,
                    const std::string& where) {
  const char name = char('x' + a);
  for (double c : coords)
    if (!std::isfinite(c)) throw InputError(file, where, std::string(1, name) + " coordinates must be finite");
  const bool decreasing = coords.size() >= 2 && coords[1] < coords[0];
  if (decreasing) {
    for (double& c : coords) c = -c;
    grid.axes[a] = -grid.axes[a];
  }
  for (size_t i = 1; i < coords.size(); ++i)
    if (!(coords[i] > coords[i - 1]))
      throw InputError(file, where,
                       std::string(1, name) + " coordinates must be strictly monotonic (spacing non-zero); " +
                           "samples " + std::to_string(i - 1) + " and " + std::to_string(i) + " are not");
  grid.coords[size_t(a)] = std::move(coords);
}

void setEquallySpaced(RegularGrid& grid, const glm::dmat3& step, const glm::dvec3& origin, const std::string& file,
                      const std::string& where) {
  for (int a = 0; a < 3; ++a) {
    const double h = glm::length(step[a]);
    if (!std::isfinite(h) || h == 0.0)
      throw InputError(file, where, "the step along index axis " + std::to_string(a) + " is " +
                                        (h == 0.0 ? "zero" : "not finite") + "; expected a non-zero vector");
    grid.axes[a] = step[a] / h;
    setLatticeAxis(grid, a, equallySpaced(grid.dims[size_t(a)], h), file, where);
  }
  if (!std::isfinite(origin.x) || !std::isfinite(origin.y) || !std::isfinite(origin.z))
    throw InputError(file, where, "the position of the first sample is not finite");
  grid.origin = origin;
}

void checkDimensions(const std::array<int, 3>& d, const std::string& file, const std::string& where) {
  if (d[0] < 2 || d[1] < 2 || d[2] < 2)
    throw InputError(file, where,
                     "dimensions " + std::to_string(d[0]) + " x " + std::to_string(d[1]) + " x " +
                         std::to_string(d[2]) + " describe no volume cells (each must be at least 2)");
  if (double(d[0]) * double(d[1]) * double(d[2]) > double(std::numeric_limits<int32_t>::max()))
    throw InputError(file, where, "too many samples for 32-bit indices");
}

void validateGrid(const RegularGrid& grid, const std::string& file) {
  const auto& d = grid.dims;
  checkDimensions(d, file, "dimensions");
  for (int a = 0; a < 3; ++a)
    if (grid.coords[size_t(a)].size() != size_t(d[size_t(a)]))
      throw InputError(file, "dimensions", std::string(1, char('x' + a)) + " axis has " +
                                               std::to_string(grid.coords[size_t(a)].size()) +
                                               " coordinates for " + std::to_string(d[size_t(a)]) + " samples");
  const double det = glm::determinant(grid.axes);
  if (!std::isfinite(det) || det == 0.0 || !std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y) ||
      !std::isfinite(grid.origin.z))
    throw InputError(file, "orientation", "the grid's origin and axis directions must be finite and its axes "
                                          "linearly independent");
  for (const MeshField& f : grid.fields) {
    const int64_t n = f.location == FieldLocation::Vertex ? grid.pointCount() : grid.cellCount();
    if (f.components < 1 || int64_t(f.values.size()) != n * f.components)
      throw InputError(file, "field '" + f.name + "'",
                       "has " + std::to_string(f.values.size()) + " values, expected " + std::to_string(n) +
                           (f.location == FieldLocation::Vertex ? " samples" : " cells") + " x " +
                           std::to_string(f.components) + " components");
  }
}

TetMesh tetrahedralize(const RegularGrid& grid) {
  TetMesh mesh;
  mesh.diagnostics = grid.diagnostics;
  mesh.points.reserve(size_t(grid.pointCount()));
  for (int k = 0; k < grid.dims[2]; ++k)
    for (int j = 0; j < grid.dims[1]; ++j)
      for (int i = 0; i < grid.dims[0]; ++i) mesh.points.push_back(grid.point(i, j, k));
  mesh.diagnostics.source_cells["voxel"] = grid.cellCount();
  std::vector<int64_t> tetSource;
  appendStructuredGridAsTets(grid.dims, mesh.points, {}, mesh.tets, mesh.diagnostics, tetSource);
  for (const MeshField& f : grid.fields)
    mesh.fields.push_back(f.location == FieldLocation::Vertex ? f : cellFieldPerTet(f, tetSource));
  return mesh;
}

}  // namespace vkvr
