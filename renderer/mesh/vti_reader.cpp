// VTK XML ImageData (.vti) reader: the lattice of WholeExtent placed by
// Origin, Spacing and Direction, the pieces' point and cell data gathered
// over it (mesh/vtk_xml.h decodes the arrays).
#include <string>
#include <vector>

#include "mesh/readers.h"
#include "mesh/vtk_xml.h"

namespace vkvr {

RegularGrid readVti(const std::filesystem::path& file) {
  const VtkXmlFile vti(file, "ImageData");
  const XmlElement& image = vti.dataset();
  const Extent whole = vti.wholeExtent();
  const std::vector<double> zero{0, 0, 0}, one{1, 1, 1}, identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::vector<double> origin = vti.numbersAttribute(image, "Origin", 3, &zero);
  const std::vector<double> spacing = vti.numbersAttribute(image, "Spacing", 3, &one);
  // Row-major: physical = Origin + Direction * (i sx, j sy, k sz), i, j, k extent indices.
  const std::vector<double> direction = vti.numbersAttribute(image, "Direction", 9, &identity);

  RegularGrid grid;
  glm::dmat3 step;
  glm::dvec3 first{origin[0], origin[1], origin[2]};
  for (int a = 0; a < 3; ++a) {
    grid.dims[size_t(a)] = int(whole.samples(a));
    for (int r = 0; r < 3; ++r) step[a][r] = direction[size_t(3 * r + a)] * spacing[size_t(a)];
    first += step[a] * double(whole.bounds[size_t(2 * a)]);
  }
  const std::string where = vti.describe(image);
  checkDimensions(grid.dims, vti.path(), where + " WholeExtent");
  setEquallySpaced(grid, step, first, vti.path(), where + " Spacing/Direction");
  validateGrid(grid, vti.path());
  grid.fields = vti.structuredFields(whole);
  if (!grid.fields.empty()) grid.sampleType = grid.fields.front().sampleType;
  return grid;
}

}  // namespace vkvr
