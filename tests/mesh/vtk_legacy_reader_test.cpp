#include <cstring>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"

namespace vkvr {
namespace {

using test::expectInputError;
using test::meshVolume;

const MeshField& field(const TetMesh& m, const std::string& name) {
  const MeshField* f = m.findField(name);
  if (!f) throw std::runtime_error("no field " + name);
  return *f;
}

std::pair<double, double> range(const MeshField& f) {
  const auto [lo, hi] = std::minmax_element(f.values.begin(), f.values.end());
  return {*lo, *hi};
}

// Contents of tests/data/mesh/mixed.vtk (a unit hex, a wedge on its x = 1
// face, a pyramid on its top, a tet on the pyramid's front face, a triangle).
const std::vector<glm::dvec3> kMixedPoints = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0},      {0, 1, 0},
                                              {0, 0, 1}, {1, 0, 1}, {1, 1, 1},      {0, 1, 1},
                                              {.5, .5, 1.5}, {2, 0, 0}, {2, 1, 0}, {.5, -.5, 1.5}};
const std::vector<double> kMixedS = {0, 1, 3, 2, 3, 4, 6, 5, 5.5, 2, 4, 4};

// What readers must give for the mixed mesh, whatever its file format.
void expectMixedMesh(const TetMesh& m) {
  EXPECT_EQ(m.points, kMixedPoints);
  EXPECT_EQ(m.tets.size(), 12u);  // 6 + 3 + 2 + 1
  EXPECT_EQ(m.diagnostics.source_cells,
            (std::map<std::string, int64_t>{
                {"hexahedron", 1}, {"wedge", 1}, {"pyramid", 1}, {"tetra", 1}, {"triangle", 1}}));
  EXPECT_EQ(m.diagnostics.skipped_cells, 1);
  EXPECT_EQ(m.diagnostics.inverted_cells, 0);  // every cell in its format's valid vertex order
  EXPECT_EQ(m.diagnostics.degenerate_cells, 0);
  EXPECT_NEAR(meshVolume(m), 1.0 + 0.5 + 1.0 / 6.0 + 1.0 / 12.0, 1e-12);
  EXPECT_EQ(test::facesSeen(m, 1), 20);
  EXPECT_EQ(field(m, "s").values, kMixedS);
  EXPECT_EQ(field(m, "s").location, FieldLocation::Vertex);
  const MeshField& v = field(m, "v");
  ASSERT_EQ(v.components, 3);
  for (size_t i = 0; i < kMixedPoints.size(); ++i)
    EXPECT_EQ(glm::dvec3(v.values[3 * i], v.values[3 * i + 1], v.values[3 * i + 2]), kMixedPoints[i]);
  // Cell data follows the split: 6 tets of the hex, 3 of the wedge, 2 of the pyramid, 1 tet.
  const MeshField& mat = field(m, "material");
  EXPECT_EQ(mat.location, FieldLocation::Cell);
  EXPECT_EQ(mat.values, (std::vector<double>{0, 0, 0, 0, 0, 0, 10, 10, 10, 20, 20, 30}));
}

TEST(VtkLegacy, AsciiUnstructuredGridWithEveryVolumeCellType) {
  const TetMesh m = toTetMesh(readVtkLegacy(test::testData("mesh/mixed.vtk")));
  expectMixedMesh(m);
  std::vector<double> index(12);
  std::iota(index.begin(), index.end(), 0.0);
  EXPECT_EQ(field(m, "index").values, index);  // a FIELD array in POINT_DATA
}

// ---- BINARY files, written here byte by byte (big-endian, as the format says).

struct BigEndian {
  std::string bytes;
  template <class T>
  BigEndian& put(T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    for (size_t i = sizeof(T); i-- > 0;) bytes += char(b[i]);  // little-endian host: reverse
    return *this;
  }
  BigEndian& text(const std::string& t) {
    bytes += t;
    return *this;
  }
};

TEST(VtkLegacy, BigEndianHelperWritesKnownBytes) {
  EXPECT_EQ(BigEndian().put(1.0f).bytes, std::string("\x3f\x80\x00\x00", 4));
  EXPECT_EQ(BigEndian().put(int32_t(0x01020304)).bytes, "\x01\x02\x03\x04");
  EXPECT_EQ(BigEndian().put(-2.0).bytes, std::string("\xc0\x00\x00\x00\x00\x00\x00\x00", 8));
}

const std::vector<std::vector<int32_t>> kMixedCells = {
    {0, 1, 2, 3, 4, 5, 6, 7}, {1, 9, 5, 2, 10, 6}, {4, 5, 6, 7, 8}, {4, 5, 8, 11}, {0, 1, 2}};
const std::vector<int32_t> kMixedTypes = {12, 13, 14, 10, 5};

// The mixed mesh as BINARY legacy VTK; cellsAt receives the byte offset of
// each cell's entry. modern: VTK 5.x OFFSETS/CONNECTIVITY cells.
std::string binaryMixed(bool modern, std::vector<size_t>* cellsAt = nullptr) {
  BigEndian w;
  w.text("# vtk DataFile Version 5.1\nvkvr binary test\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 12 float\n");
  for (const auto& p : kMixedPoints) w.put(float(p.x)).put(float(p.y)).put(float(p.z));
  if (modern) {
    w.text("\nCELLS 6 26\nOFFSETS vtktypeint64\n");
    int64_t off = 0;
    w.put(off);
    for (const auto& c : kMixedCells) w.put(off += int64_t(c.size()));
    w.text("\nCONNECTIVITY vtktypeint64\n");
    for (const auto& c : kMixedCells)
      for (int32_t v : c) w.put(int64_t(v));
  } else {
    w.text("\nCELLS 5 31\n");
    for (const auto& c : kMixedCells) {
      if (cellsAt) cellsAt->push_back(w.bytes.size());
      w.put(int32_t(c.size()));
      for (int32_t v : c) w.put(v);
    }
  }
  w.text("\nCELL_TYPES 5\n");
  for (int32_t t : kMixedTypes) w.put(t);
  w.text("\nCELL_DATA 5\nSCALARS material short 1\nLOOKUP_TABLE default\n");
  for (int16_t m : {0, 10, 20, 30, 40}) w.put(m);
  w.text("\nPOINT_DATA 12\nSCALARS s double 1\nLOOKUP_TABLE default\n");
  for (double s : kMixedS) w.put(s);
  w.text("\nVECTORS v float\n");
  for (const auto& p : kMixedPoints) w.put(float(p.x)).put(float(p.y)).put(float(p.z));
  w.text("\nFIELD attributes 1\nindex 1 12 unsigned_char\n");
  for (int i = 0; i < 12; ++i) w.bytes += char(200 + i);
  w.text("\n");
  return w.bytes;
}

TEST(VtkLegacy, BinaryBigEndianClassicCells) {
  const TetMesh m = toTetMesh(readVtkLegacy(test::writeTemp("mixed_binary.vtk", binaryMixed(false))));
  expectMixedMesh(m);
  EXPECT_EQ(field(m, "index").values[11], 211.0);  // unsigned_char, not sign-extended
}

TEST(VtkLegacy, BinaryBigEndianOffsetsConnectivityCells) {
  expectMixedMesh(toTetMesh(readVtkLegacy(test::writeTemp("mixed_binary51.vtk", binaryMixed(true)))));
}

TEST(VtkLegacy, AsciiOffsetsConnectivityCells) {
  std::string t = test::readText(test::testData("mesh/mixed.vtk"));
  const std::string classic = "CELLS 5 31\n8 0 1 2 3 4 5 6 7\n6 1 9 5 2 10 6\n5 4 5 6 7 8\n4 4 5 8 11\n3 0 1 2\n";
  ASSERT_NE(t.find(classic), std::string::npos);
  t.replace(t.find(classic), classic.size(),
            "CELLS 6 26\nOFFSETS vtktypeint64\n0 8 14 19 23 26\nCONNECTIVITY vtktypeint64\n"
            "0 1 2 3 4 5 6 7 1 9 5 2 10 6 4 5 6 7 8 4 5 8 11 0 1 2\n");
  expectMixedMesh(toTetMesh(readVtkLegacy(test::writeTemp("mixed51.vtk", t))));
}

TEST(VtkLegacy, StructuredGridCellAndPointData) {
  const TetMesh m = toTetMesh(readVtkLegacy(test::testData("mesh/grid.vtk")));
  EXPECT_EQ(m.points.size(), 12u);
  EXPECT_EQ(m.points[5], glm::dvec3(2, 1, 0));  // i fastest
  EXPECT_EQ(m.tets.size(), 12u);
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), 2);
  EXPECT_NEAR(meshVolume(m), 2.0, 1e-12);
  EXPECT_EQ(test::facesSeen(m, 1), 20);  // the box [0,2]x[0,1]x[0,1]: 10 unit squares
  EXPECT_EQ(field(m, "c").values, (std::vector<double>{7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8}));
  EXPECT_EQ(field(m, "s").values[11], 11.0);
}

TEST(VtkLegacy, StructuredPointsFromOriginAndSpacing) {
  const TetMesh m = toTetMesh(readVtkLegacy(test::testData("mesh/image.vtk")));
  ASSERT_EQ(m.points.size(), 18u);
  EXPECT_EQ(m.points[0], glm::dvec3(1, 2, 3));
  EXPECT_EQ(m.points[17], glm::dvec3(2, 4, 5));
  EXPECT_EQ(m.tets.size(), 4u * 6u);  // 2 x 2 x 1 voxels, 6 tets each
  EXPECT_NEAR(meshVolume(m), 1.0 * 2.0 * 2.0, 1e-12);
  EXPECT_EQ(m.diagnostics.source_cells.at("voxel"), 4);
  EXPECT_EQ(range(field(m, "density")), std::make_pair(0.0, 255.0));
}

TEST(VtkLegacy, RectilinearGrid) {
  const std::string t =
      "# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 2 3 2\n"
      "X_COORDINATES 2 float\n0 2\nY_COORDINATES 3 double\n0 1 3\nZ_COORDINATES 2 float\n-1 1\n";
  const TetMesh m = toTetMesh(readVtkLegacy(test::writeTemp("rect.vtk", t)));
  EXPECT_EQ(m.points.size(), 12u);
  EXPECT_EQ(m.points[5], glm::dvec3(2, 3, -1));
  EXPECT_NEAR(meshVolume(m), 2.0 * 3.0 * 2.0, 1e-12);
}

// ---- Lattices stay lattices (for trilinear interpolation).

const RegularGrid& lattice(const GridData& d) {
  if (!std::holds_alternative<RegularGrid>(d)) throw std::runtime_error("not a lattice");
  return std::get<RegularGrid>(d);
}

TEST(VtkLegacy, StructuredPointsAreALattice) {
  const GridData d = readVtkLegacy(test::testData("mesh/image.vtk"));
  const RegularGrid& g = lattice(d);
  EXPECT_EQ(g.dims, (std::array<int, 3>{3, 3, 2}));
  EXPECT_EQ(g.coords[0], (std::vector<double>{0, 0.5, 1}));
  EXPECT_EQ(g.coords[2], (std::vector<double>{0, 2}));
  EXPECT_FALSE(g.rectilinear);
  EXPECT_EQ(g.sampleType, "uint8");
  EXPECT_EQ(g.point(2, 2, 1), glm::dvec3(2, 4, 5));
  ASSERT_EQ(g.fields.size(), 1u);
  EXPECT_EQ(g.fields[0].values.size(), 18u);
  EXPECT_EQ(g.fields[0].values[17], 255.0);
}

TEST(VtkLegacy, NegativeSpacingAndDecreasingCoordinatesFoldIntoTheAxes) {
  const std::string sp =
      "# vtk DataFile Version 3.0\nn\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 3\n"
      "ORIGIN 1 0 0\nSPACING -0.5 1 1\nCELL_DATA 2\nSCALARS c float\nLOOKUP_TABLE default\n4 5\n";
  const GridData a = readVtkLegacy(test::writeTemp("negative_spacing.vtk", sp));
  const RegularGrid& g = lattice(a);
  EXPECT_EQ(g.coords[0], (std::vector<double>{0, 0.5}));
  EXPECT_EQ(g.point(1, 0, 0), glm::dvec3(0.5, 0, 0));  // still 1 + 1 * (-0.5)
  ASSERT_EQ(g.fields.size(), 1u);
  EXPECT_EQ(g.fields[0].location, FieldLocation::Cell);
  EXPECT_EQ(g.fields[0].values, (std::vector<double>{4, 5}));  // per cell, not per tet
  const std::string rect =
      "# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 3 2 2\n"
      "X_COORDINATES 3 float\n3 1 0\nY_COORDINATES 2 float\n0 1\nZ_COORDINATES 2 float\n0 1\n";
  const GridData b = readVtkLegacy(test::writeTemp("decreasing.vtk", rect));
  const RegularGrid& r = lattice(b);
  EXPECT_TRUE(r.rectilinear);
  EXPECT_EQ(r.coords[0], (std::vector<double>{-3, -1, 0}));
  EXPECT_EQ(r.point(1, 1, 1), glm::dvec3(1, 1, 1));
  EXPECT_NEAR(meshVolume(toTetMesh(b)), 3.0, 1e-12);
}

TEST(VtkLegacy, LatticeAxesMustBeStrictlyMonotonic) {
  const std::string zero =
      "# vtk DataFile Version 3.0\nz\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
      "ORIGIN 0 0 0\nSPACING 1 0 1\n";
  const auto f = test::writeTemp("zero_spacing.vtk", zero);
  expectInputError([&] { readVtkLegacy(f); }, f.string(), {"line 7", "y coordinates", "strictly monotonic"});
  const std::string zigzag =
      "# vtk DataFile Version 3.0\nr\nASCII\nDATASET RECTILINEAR_GRID\nDIMENSIONS 3 2 2\n"
      "X_COORDINATES 3 float\n0 2 1\nY_COORDINATES 2 float\n0 1\nZ_COORDINATES 2 float\n0 1\n";
  const auto g = test::writeTemp("zigzag.vtk", zigzag);
  expectInputError([&] { readVtkLegacy(g); }, g.string(), {"line 7", "x coordinates", "samples 1 and 2"});
}

// ---- Corrupted files: each must give an InputError naming the file and the line.

struct Corruption {
  const char* name;
  std::string from, to;  // replace the first `from` by `to`
  std::vector<std::string> expect;
  bool truncate = false;  // and cut the file there
};

void PrintTo(const Corruption& c, std::ostream* os) { *os << c.name; }

class VtkLegacyCorrupt : public testing::TestWithParam<Corruption> {};

TEST_P(VtkLegacyCorrupt, FailsWithFileAndLine) {
  const Corruption& c = GetParam();
  std::string t = test::readText(test::testData("mesh/mixed.vtk"));
  const size_t at = t.find(c.from);
  ASSERT_NE(at, std::string::npos) << c.from;
  t = t.substr(0, at) + c.to + (c.truncate ? "" : t.substr(at + c.from.size()));
  const auto file = test::writeTemp(std::string(c.name) + ".vtk", t);
  try {
    readVtkLegacy(file);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    for (const auto& p : c.expect) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Variants, VtkLegacyCorrupt,
    testing::Values(
        Corruption{"not_vtk", "# vtk DataFile Version 3.0", "# something else", {"line 1", "not a VTK legacy file"}},
        Corruption{"bad_encoding", "ASCII\n", "TEXT\n", {"line 3", "ASCII or BINARY"}},
        Corruption{"polydata", "UNSTRUCTURED_GRID", "POLYDATA", {"line 4", "no volume cells"}},
        Corruption{"garbage_number", "1 1 1   0 1 1", "1 1 1   0 x1 1", {"line 7", "'x1'"}},
        Corruption{"nan_coordinate", "0.5 0.5 1.5\n2 0 0", "0.5 nan 1.5\n2 0 0", {"line 8", "non-finite"}},
        Corruption{"inf_coordinate", "2 0 0   2 1 0", "2 0 0   inf 1 0", {"line 9", "non-finite"}},
        Corruption{"too_many_points", "POINTS 12 float", "POINTS 13 float", {"line 11", "'CELLS'"}},
        Corruption{"index_out_of_range", "4 4 5 8 11", "4 4 5 8 12", {"line 15", "cell 3", "index 12 out of range"}},
        Corruption{"negative_index", "3 0 1 2", "3 0 -1 2", {"line 16", "index -1 out of range"}},
        Corruption{"cells_size_short", "CELLS 5 31", "CELLS 5 30", {"line 16", "cell 4", "runs past"}},
        Corruption{"cells_size_long", "CELLS 5 31", "CELLS 5 32", {"line 17", "'CELL_TYPES'"}},
        Corruption{"hex_short", "CELLS 5 31\n8 0 1 2 3 4 5 6 7", "CELLS 5 30\n7 0 1 2 3 4 5 6",
                   {"line 12", "hexahedron needs 8 points, has 7"}},
        Corruption{"unknown_cell_type", "13\n14\n10", "13\n42\n10", {"line 20", "unsupported cell type 42"}},
        Corruption{"quadratic_cell_type", "13\n14\n10", "13\n14\n24", {"line 21", "unsupported cell type 24"}},
        Corruption{"type_count", "CELL_TYPES 5", "CELL_TYPES 4", {"line 22", "unexpected keyword '5'"}},
        Corruption{"bad_data_type", "SCALARS s float", "SCALARS s float16", {"line 28", "'float16'"}},
        Corruption{"cell_data_count", "CELL_DATA 5", "CELL_DATA 4", {"line 26", "unknown keyword '40'"}},
        Corruption{"point_data_count", "POINT_DATA 12", "POINT_DATA 13", {"line 31", "'VECTORS'"}},
        Corruption{"truncated_points", "0.5 0.5 1.5\n", "0.5 0.5", {"line 5", "file too short"}, true},
        Corruption{"truncated_cells", "5 4 5 6 7 8", "5 4 5", {"line 11", "file too short"}, true},
        Corruption{"truncated_types", "10\n5\nCELL_DATA", "10\n", {"line 22", "unexpected end of file"}, true},
        Corruption{"truncated_field", "0 1 2 3 4 5 6 7 8 9 10 11", "0 1 2", {"file too short", "FIELD array 'index'"},
                   true}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(VtkLegacy, EveryTruncationInsideABinaryBlockFailsWithAByteOffset) {
  const std::string full = binaryMixed(false);
  const size_t headerEnd = full.find("BINARY") + 6;
  for (size_t len = 0; len + 1 < full.size(); len += 3) {
    const auto file = test::writeTemp("truncated.vtk", full.substr(0, len));
    try {
      readVtkLegacy(file);
      // Only a cut between sections leaves a valid (smaller) file.
      EXPECT_TRUE(full[len] == '\n' || full[len - 1] == '\n') << "truncated to " << len << " bytes, read without error";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(len >= headerEnd ? "byte " : "line "), std::string::npos) << len << ": " << msg;
    }
  }
}

TEST(VtkLegacy, BinaryIndexOutOfRangeNamesTheCellsByteOffset) {
  std::vector<size_t> cellsAt;
  std::string b = binaryMixed(false, &cellsAt);
  b[cellsAt[3] + 4 * 4 + 3] = char(99);  // last id of the tet: 11 -> 99
  const auto file = test::writeTemp("bad_index.vtk", b);
  expectInputError([&] { readVtkLegacy(file); }, file.string(),
                   {"byte " + std::to_string(cellsAt[3]), "index 99 out of range"});
}

TEST(VtkLegacy, HugeCountsAreRefusedBeforeAllocating) {
  const std::string header = "# vtk DataFile Version 3.0\nh\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 2000000000 double\n";
  const auto file = test::writeTemp("huge.vtk", header + "1234");
  expectInputError([&] { readVtkLegacy(file); }, file.string(),
                   {"byte " + std::to_string(header.size()), "short binary block"});
  const auto grid = test::writeTemp(
      "huge_grid.vtk", "# vtk DataFile Version 3.0\nh\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 5000 5000 5000\n");
  expectInputError([&] { readVtkLegacy(grid); }, grid.string(), {"line 5", "too many points"});
}

TEST(VtkLegacy, AttributeCountsMustMatchTheMesh) {
  std::string t = test::readText(test::testData("mesh/mixed.vtk"));
  t = t.substr(0, t.find("CELL_DATA")) + "CELL_DATA 5\nPOINT_DATA 1\n";
  const auto file = test::writeTemp("counts.vtk", t);
  expectInputError([&] { readVtkLegacy(file); }, file.string(), {"line 24", "POINT_DATA 1", "12 points"});
}

TEST(VtkLegacy, AFileOfOnlyTrianglesIsRefused) {
  const auto file = test::writeTemp("tri.vtk",
                                    "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 3 float\n"
                                    "0 0 0 1 0 0 0 1 0\nCELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n5\n");
  expectInputError([&] { readVtkLegacy(file); }, file.string(), {"no volume cells"});
}

TEST(VtkLegacy, RandomGarbageNeverCrashes) {
  std::mt19937 rng(3);
  const std::string base = binaryMixed(false);
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = base;
    for (int k = 0; k < 4; ++k) b[size_t(rng() % b.size())] = char(rng());
    const auto file = test::writeTemp("garbage.vtk", b);
    try {
      readVtkLegacy(file);  // some flips land in harmless bytes
    } catch (const InputError&) {
    }
  }
}

// ---- The real data sets (../shared/data), with their verified counts.

class VtkLegacyRealData : public testing::Test {
 protected:
  TetMesh read(const std::string& rel) {
    const auto file = test::sharedData(rel);
    if (!std::filesystem::exists(file)) return {};
    return toTetMesh(readVtkLegacy(file));
  }
};

#define SKIP_WITHOUT(rel) \
  if (!std::filesystem::exists(test::sharedData(rel))) GTEST_SKIP() << "no shared data " << rel

void expectRange(const MeshField& f, double lo, double hi) {
  const auto [a, b] = range(f);
  EXPECT_NEAR(a, lo, 1e-5 * std::max(1.0, std::abs(lo)));
  EXPECT_NEAR(b, hi, 1e-5 * std::max(1.0, std::abs(hi)));
}

TEST_F(VtkLegacyRealData, Spx) {
  SKIP_WITHOUT("spx/spx.vtk");
  const TetMesh m = read("spx/spx.vtk");
  EXPECT_EQ(m.points.size(), 2896u);
  EXPECT_EQ(m.tets.size(), 12936u);
  EXPECT_EQ(m.diagnostics.inverted_cells, 0);
  EXPECT_EQ(m.diagnostics.degenerate_cells, 0);
  expectRange(field(m, "scalars"), 0.0, 2.254);
  EXPECT_NEAR(meshVolume(m), 118.38, 0.01);
}

TEST_F(VtkLegacyRealData, BundledSpxIsTheSharedOne) {
  const auto bundled = std::filesystem::path(VKVR_SOURCE_DIR) / "data/spx/spx.vtk";
  const TetMesh m = toTetMesh(readVtkLegacy(bundled));
  EXPECT_EQ(m.points.size(), 2896u);
  EXPECT_EQ(m.tets.size(), 12936u);
  SKIP_WITHOUT("spx/spx.vtk");
  EXPECT_EQ(test::readText(bundled), test::readText(test::sharedData("spx/spx.vtk")));
}

TEST_F(VtkLegacyRealData, PostPressureIsAFieldArray) {
  SKIP_WITHOUT("lox_post_tets_vtk/post.vtk");
  const TetMesh m = read("lox_post_tets_vtk/post.vtk");
  EXPECT_EQ(m.points.size(), 2288u);
  EXPECT_EQ(m.tets.size(), 8750u);
  EXPECT_EQ(m.diagnostics.inverted_cells, 0);
  ASSERT_EQ(m.fields.size(), 1u);  // the dataset-level "Properties" FieldData is not mesh data
  expectRange(field(m, "Pressure"), 0.355368, 1.64124);
}

TEST_F(VtkLegacyRealData, TorusFlatTetsAreDroppedAndInvertedOnesCounted) {
  SKIP_WITHOUT("torus_tets/torus.vtk");
  const TetMesh m = read("torus_tets/torus.vtk");
  EXPECT_EQ(m.points.size(), 1800u);
  EXPECT_EQ(m.diagnostics.source_cells.at("tetra"), 9216);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 30);  // the 30 exactly flat tets
  EXPECT_EQ(m.diagnostics.dropped_cells, 30);
  EXPECT_EQ(m.diagnostics.inverted_cells, 4626);  // negative signed volume in the file
  EXPECT_EQ(m.tets.size(), 9216u - 30u);
  EXPECT_GT(test::minTetVolume(m), 0.0);
  expectRange(field(m, "scalars"), -12.7313, 13.0111);
}

TEST_F(VtkLegacyRealData, TetraMesh) {
  SKIP_WITHOUT("vtk_tetramesh_small/tetraMesh.vtk");
  const TetMesh m = read("vtk_tetramesh_small/tetraMesh.vtk");
  EXPECT_EQ(m.points.size(), 55u);
  EXPECT_EQ(m.tets.size(), 160u);
  EXPECT_EQ(m.diagnostics.inverted_cells, 80);
  expectRange(field(m, "scalars"), 0, 4);
}

TEST_F(VtkLegacyRealData, IronProtIsA68CubedLattice) {
  SKIP_WITHOUT("ironprot_pt_reference/ironProt.vtk");
  const GridData d = readVtkLegacy(test::sharedData("ironprot_pt_reference/ironProt.vtk"));
  const RegularGrid& g = lattice(d);
  EXPECT_EQ(g.dims, (std::array<int, 3>{68, 68, 68}));
  EXPECT_EQ(g.coords[1][67], 67.0);
  EXPECT_EQ(g.origin, glm::dvec3(0.0));
  EXPECT_EQ(g.sampleType, "uint8");
  ASSERT_EQ(g.fields.size(), 1u);
  EXPECT_EQ(g.fields[0].values.size(), 68u * 68u * 68u);
}

TEST_F(VtkLegacyRealData, IronProtReadsAsVtksStructuredPointsReaderReadsIt) {
  SKIP_WITHOUT("ironprot_pt_reference/ironProt.vtk");
  const auto file = test::sharedData("ironprot_pt_reference/ironProt.vtk");
  const test::WriterRun& run = test::runWriter("vtk_read.py", file.string());
  ASSERT_TRUE(run.error.empty()) << run.error;
  const auto& vtk = run.manifest["files"][0];
  const GridData d = readVtkLegacy(file);
  const RegularGrid& g = lattice(d);
  EXPECT_EQ(g.dims, (std::array<int, 3>{vtk["dims"][0], vtk["dims"][1], vtk["dims"][2]}));
  EXPECT_EQ(g.point(0, 0, 0), glm::dvec3(vtk["first"][0], vtk["first"][1], vtk["first"][2]));
  EXPECT_EQ(g.point(67, 67, 67), glm::dvec3(vtk["last"][0], vtk["last"][1], vtk["last"][2]));
  EXPECT_EQ(g.sampleType, vtk["type"].get<std::string>());
  EXPECT_EQ(g.fields[0].sampleType, "uint8");
  EXPECT_EQ(g.fields[0].values, test::readDoubles(run.dir / "0.f64"));
}

TEST_F(VtkLegacyRealData, IronProtStructuredPointsSixTetsPerVoxel) {
  SKIP_WITHOUT("ironprot_pt_reference/ironProt.vtk");
  const TetMesh m = read("ironprot_pt_reference/ironProt.vtk");
  EXPECT_EQ(m.points.size(), 68u * 68u * 68u);
  EXPECT_EQ(m.diagnostics.source_cells.at("voxel"), 67 * 67 * 67);
  EXPECT_EQ(m.tets.size(), 6u * 67u * 67u * 67u);
  EXPECT_NEAR(meshVolume(m), 67.0 * 67.0 * 67.0, 1e-9 * 67.0 * 67.0 * 67.0);
  expectRange(field(m, "scalars"), 0, 255);
  const MeshField& s = field(m, "scalars");
  EXPECT_EQ(std::count_if(s.values.begin(), s.values.end(), [](double v) { return v >= 80; }), 16395);
}

}  // namespace
}  // namespace vkvr
