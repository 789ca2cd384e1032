// RegularGrid: its placement, its checks, and its split into tets (the
// lattice under linear interpolation) against sizes known independently.
#include <gtest/gtest.h>

#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "mesh/regular_grid.h"

namespace vkvr {
namespace {

using test::expectInputError;
using test::meshVolume;

// A 3 x 2 x 2 lattice with spacing (1, 2, 0.5), axes rotated 90 degrees about
// z and sheared, a vertex field equal to the sample index and a cell field.
RegularGrid shearedGrid() {
  RegularGrid g;
  g.dims = {3, 2, 2};
  g.origin = {1, 2, 3};
  g.axes = glm::dmat3(glm::dvec3(0, 1, 0), glm::dvec3(-1, 0, 0), glm::dvec3(0.5, 0, 1));  // columns
  setLatticeAxis(g, 0, equallySpaced(3, 1.0), "g", "x");
  setLatticeAxis(g, 1, equallySpaced(2, 2.0), "g", "y");
  setLatticeAxis(g, 2, equallySpaced(2, 0.5), "g", "z");
  MeshField s{"s", FieldLocation::Vertex, 1, {}};
  for (int i = 0; i < 12; ++i) s.values.push_back(i);
  g.fields = {s, MeshField{"c", FieldLocation::Cell, 1, {7, 8}}};
  return g;
}

TEST(RegularGrid, PointsArePlacedByOriginAxesAndCoordinates) {
  const RegularGrid g = shearedGrid();
  EXPECT_NO_THROW(validateGrid(g, "g"));
  EXPECT_EQ(g.pointCount(), 12);
  EXPECT_EQ(g.cellCount(), 2);
  // (i, j, k) = (2, 1, 1): lattice (2, 2, 0.5) -> 1 + (-2 + 0.25), 2 + 2, 3 + 0.5
  EXPECT_EQ(g.point(2, 1, 1), glm::dvec3(-0.75, 4, 3.5));
}

TEST(RegularGrid, TetrahedralizeKeepsVolumeSamplesAndCellData) {
  const TetMesh m = tetrahedralize(shearedGrid());
  ASSERT_EQ(m.points.size(), 12u);
  EXPECT_EQ(m.points[11], glm::dvec3(-0.75, 4, 3.5));
  EXPECT_EQ(m.tets.size(), 12u);
  // The lattice box is 2 x 2 x 0.5; the shear keeps the volume, |det axes| = 1.
  EXPECT_NEAR(meshVolume(m), 2.0, 1e-12);
  EXPECT_GT(test::minTetVolume(m), 0.0);
  EXPECT_EQ(test::facesSeen(m, 1), 20);  // 2 x 1 x 1 cells: 10 boundary quads
  EXPECT_EQ(m.diagnostics.source_cells.at("voxel"), 2);
  ASSERT_EQ(m.fields.size(), 2u);
  EXPECT_EQ(m.fields[0].values[11], 11.0);
  EXPECT_EQ(m.fields[1].values, (std::vector<double>{7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8}));
}

TEST(RegularGrid, ChecksNameWhatIsWrong) {
  RegularGrid flat = shearedGrid();
  flat.dims[2] = 1;
  flat.coords[2] = {0};
  flat.fields.clear();
  expectInputError([&] { validateGrid(flat, "flat.nrrd"); }, "flat.nrrd", {"3 x 2 x 1", "at least 2"});
  RegularGrid singular = shearedGrid();
  singular.axes[2] = singular.axes[0];
  expectInputError([&] { validateGrid(singular, "s.nii"); }, "s.nii", {"linearly independent"});
  RegularGrid shortField = shearedGrid();
  shortField.fields[1].values.pop_back();
  expectInputError([&] { validateGrid(shortField, "f.vti"); }, "f.vti", {"field 'c'", "has 1 values, expected 2 cells"});
  RegularGrid nan = shearedGrid();
  expectInputError([&] { setLatticeAxis(nan, 0, {0, NAN, 2}, "n.vtr", "byte 12"); }, "n.vtr",
                   {"byte 12", "x coordinates must be finite"});
}

}  // namespace
}  // namespace vkvr
