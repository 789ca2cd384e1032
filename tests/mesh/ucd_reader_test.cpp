#include <gtest/gtest.h>

#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"

namespace vkvr {
namespace {

// tests/data/mesh/mixed.inp is tests/data/mesh/mixed.vtk in UCD vertex order
// (hex top face first, pyramid apex first, prism and tet permuted as meshio's
// AVS-UCD table gives), with node ids 10..21 and cell ids 1,2,3,7,9.
TEST(Ucd, MixedCellsInUcdOrderBecomeTheSameMeshAsVtk) {
  const TetMesh u = readUcd(test::testData("mesh/mixed.inp"));
  const TetMesh v = toTetMesh(readVtkLegacy(test::testData("mesh/mixed.vtk")));
  EXPECT_EQ(u.points, v.points);
  EXPECT_EQ(u.tets, v.tets);  // same vertex sets and ids, so the same conforming split
  EXPECT_EQ(u.diagnostics.inverted_cells, 0);  // the UCD permutations give valid VTK cells
  EXPECT_EQ(u.diagnostics.skipped_cells, 1);
  EXPECT_EQ(u.diagnostics.source_cells, v.diagnostics.source_cells);
  ASSERT_NE(u.findField("s"), nullptr);
  EXPECT_EQ(u.findField("s")->values, v.findField("s")->values);
  ASSERT_NE(u.findField("v"), nullptr);
  EXPECT_EQ(u.findField("v")->components, 3);
  EXPECT_EQ(u.findField("v")->values, v.findField("v")->values);
  ASSERT_NE(u.findField("material"), nullptr);
  EXPECT_EQ(u.findField("material")->location, FieldLocation::Cell);
  EXPECT_EQ(u.findField("material")->values, v.findField("material")->values);
}

struct UcdCorruption {
  const char* name;
  std::string from, to, line, what;
};

void PrintTo(const UcdCorruption& c, std::ostream* os) { *os << c.name; }

class UcdCorrupt : public testing::TestWithParam<UcdCorruption> {};

TEST_P(UcdCorrupt, FailsWithFileAndLine) {
  const auto& c = GetParam();
  std::string t = test::readText(test::testData("mesh/mixed.inp"));
  const size_t at = t.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  t.replace(at, c.from.size(), c.to);
  const auto file = test::writeTemp(std::string(c.name) + ".inp", t);
  test::expectInputError([&] { readUcd(file); }, file.string(), {c.line, c.what});
}

INSTANTIATE_TEST_SUITE_P(
    Variants, UcdCorrupt,
    testing::Values(
        UcdCorruption{"short_header", "12 5 2 1 0", "12 5 2 1", "line 2", "nnodes ncells"},
        UcdCorruption{"duplicate_node", "11 1 0 0", "10 1 0 0", "line 4", "node id 10 given twice"},
        UcdCorruption{"nan_node", "13 0 1 0", "13 0 nan 0", "line 6", "non-finite"},
        UcdCorruption{"unknown_node", "7 3 tet 14 15 21 18", "7 3 tet 14 15 22 18", "line 18", "unknown node id 22"},
        UcdCorruption{"unknown_type", "2 1 prism", "2 1 wedge", "line 16", "unknown cell type 'wedge'"},
        UcdCorruption{"short_hex", "hex 14 15 16 17 10 11 12 13", "hex 14 15 16 17 10 11 12", "line 15",
                      "needs 8 nodes, found 7"},
        UcdCorruption{"data_sizes", "2 1 3\n", "2 1 2\n", "line 23", "expected an id and 3 values"},
        UcdCorruption{"data_unknown_id", "21 4 0.5", "22 4 0.5", "line 34", "unknown id 22"},
        UcdCorruption{"data_bad_value", "16 6 1 1 1", "16 6 1 one 1", "line 29", "'one'"},
        UcdCorruption{"too_many_nodes", "12 5 2 1 0", "13 5 2 1 0", "line 15", "expected 'id x y z'"},
        UcdCorruption{"truncated", "1 1\nmaterial, none\n1 0\n2 10\n3 20\n7 30\n9 40\n", "1 1\nmaterial, none\n1 0\n",
                      "line 38", "unexpected end of file"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Ucd, SpxCopyIsTheSameMeshWithOneDegenerateTet) {
  const auto file = test::sharedData("spx/spx.inp");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data " << file;
  const TetMesh m = readUcd(file);
  EXPECT_EQ(m.points.size(), 2896u);
  EXPECT_EQ(m.diagnostics.source_cells.at("tetra"), 12936);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 1);  // cell 1: "1 1 tet 1 1 2 21"
  EXPECT_EQ(m.diagnostics.dropped_cells, 1);
  EXPECT_EQ(m.tets.size(), 12935u);
  // UCD's tet order is the mirror of VTK's: the 12,924 tets negative in raw
  // order are valid, the 11 positive ones are the inverted cells.
  EXPECT_EQ(m.diagnostics.inverted_cells, 11);
  const MeshField* d = m.findField("density");
  ASSERT_NE(d, nullptr);
  const auto [lo, hi] = std::minmax_element(d->values.begin(), d->values.end());
  EXPECT_DOUBLE_EQ(*lo, 0.2);
  EXPECT_DOUBLE_EQ(*hi, 1.0);
  // Same geometry as spx.vtk (translated): same volume up to the one tet spx.inp lacks.
  const auto vtk = test::sharedData("spx/spx.vtk");
  if (std::filesystem::exists(vtk)) {
    EXPECT_NEAR(test::meshVolume(m), test::meshVolume(toTetMesh(readVtkLegacy(vtk))), 0.01);
  }
}

}  // namespace
}  // namespace vkvr
