// VTK XML RectilinearGrid (.vtr) reader: the lattice of WholeExtent with the
// axis coordinates of its pieces' <Coordinates>, their point and cell data
// gathered over it (mesh/vtk_xml.h decodes the arrays).
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "mesh/readers.h"
#include "mesh/vtk_xml.h"

namespace vkvr {

RegularGrid readVtr(const std::filesystem::path& file) {
  const VtkXmlFile vtr(file, "RectilinearGrid");
  const Extent whole = vtr.wholeExtent();
  RegularGrid grid;
  grid.rectilinear = true;
  for (size_t a = 0; a < 3; ++a) grid.dims[a] = int(whole.samples(int(a)));
  checkDimensions(grid.dims, vtr.path(), vtr.describe(vtr.dataset()) + " WholeExtent");
  // Each piece lists the coordinates of its own extent (index in the whole
  // extent -> coordinate); where pieces share samples they must agree.
  std::array<std::map<int64_t, double>, 3> coords;
  for (const auto& [piece, extent] : vtr.pieces(whole)) {
    const XmlElement* c = child(*piece, "Coordinates");
    if (c == nullptr) vtr.fail(*piece, "has no <Coordinates>");
    std::vector<const XmlElement*> arrays;
    for (const XmlElement& da : c->children)
      if (da.name == "DataArray") arrays.push_back(&da);
    if (arrays.size() != 3)
      vtr.fail(*c, "expected three DataArrays (x, y and z coordinates), found " + std::to_string(arrays.size()));
    for (size_t a = 0; a < 3; ++a) {
      if (vtr.components(*arrays[a]) != 1) vtr.fail(*arrays[a], "coordinates must have one component");
      const std::vector<double> v = vtr.values(*arrays[a], extent.samples(int(a)));
      const int64_t first = extent.bounds[2 * a] - whole.bounds[2 * a];
      for (size_t i = 0; i < v.size(); ++i) {
        if (!std::isfinite(v[i])) vtr.fail(*arrays[a], "non-finite coordinate at index " + std::to_string(i));
        const auto [at, added] = coords[a].emplace(first + int64_t(i), v[i]);
        if (!added && at->second != v[i])
          vtr.fail(*arrays[a], std::string(1, char('x' + a)) + " coordinate " + std::to_string(at->first) +
                                   " of the WholeExtent differs from an earlier piece's");
      }
    }
  }
  for (size_t a = 0; a < 3; ++a) {
    std::vector<double> axis;
    // The map is ordered: a hole shows as the first index that differs from its position.
    for (const auto& [index, value] : coords[a]) {
      if (index != int64_t(axis.size())) break;
      axis.push_back(value);
    }
    if (axis.size() != size_t(grid.dims[a]))
      vtr.fail(vtr.dataset(), std::string(1, char('x' + a)) + " coordinate " + std::to_string(axis.size()) +
                                  " of the WholeExtent is in no piece");
    setLatticeAxis(grid, int(a), std::move(axis), vtr.path(), vtr.describe(vtr.dataset()) + " <Coordinates>");
  }
  validateGrid(grid, vtr.path());
  grid.fields = vtr.structuredFields(whole);
  if (!grid.fields.empty()) grid.sampleType = grid.fields.front().sampleType;
  return grid;
}

}  // namespace vkvr
