#include "mesh/tetrahedralize.h"

#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "mesh/mesh_test_util.h"

namespace vkvr {
namespace {

using test::meshVolume;
using test::minTetVolume;

// One cell of each type, VTK vertex order, with its closed-form volume.
struct CellCase {
  const char* name;
  CellType type;
  std::vector<glm::dvec3> points;
  double volume;
  int tets;
};

std::vector<CellCase> cellCases() {
  const std::vector<glm::dvec3> cube = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                        {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<glm::dvec3> voxel = {cube[0], cube[1], cube[3], cube[2], cube[4], cube[5], cube[7], cube[6]};
  std::vector<glm::dvec3> box = cube;  // a 2 x 3 x 0.5 box, sheared in x by z
  for (auto& p : box) p = {2 * p.x + 0.7 * p.z, 3 * p.y, 0.5 * p.z};
  return {
      {"tetra", CellType::Tetra, {{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}}, 4.0, 1},
      {"hexahedron", CellType::Hexahedron, cube, 1.0, 6},
      {"sheared_hexahedron", CellType::Hexahedron, box, 3.0, 6},
      {"voxel", CellType::Voxel, voxel, 1.0, 6},
      {"wedge", CellType::Wedge, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 2}, {0, 1, 2}, {1, 0, 2}}, 1.0, 3},
      {"pyramid", CellType::Pyramid, {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 3}}, 4.0, 2},
  };
}

class CellSplit : public testing::TestWithParam<std::tuple<int, int>> {};

// Every cell type, under many relabellings of its global vertex ids (so every
// diagonal choice occurs): the tets are positive, fill the closed-form volume,
// and each quad face is cut through its smallest id.
TEST_P(CellSplit, FillsTheCellWithPositiveTetsAndCutsQuadsThroughTheSmallestId) {
  const CellCase c = cellCases()[size_t(std::get<0>(GetParam()))];
  const int n = int(c.points.size());
  std::vector<int32_t> ids(static_cast<size_t>(n));
  std::iota(ids.begin(), ids.end(), 0);
  std::mt19937 rng(unsigned(std::get<1>(GetParam())));
  std::shuffle(ids.begin(), ids.end(), rng);
  TetMesh m;
  m.points.resize(size_t(n));
  for (int i = 0; i < n; ++i) m.points[size_t(ids[size_t(i)])] = c.points[size_t(i)];
  EXPECT_EQ(appendCellAsTets(c.type, ids, m.points, m.tets, m.diagnostics), c.tets);
  EXPECT_NEAR(meshVolume(m), c.volume, 1e-12);
  EXPECT_GT(minTetVolume(m), 0.0);
  EXPECT_EQ(m.diagnostics.inverted_cells, 0);
  EXPECT_EQ(m.diagnostics.degenerate_cells, 0);
  EXPECT_EQ(test::facesSeen(m, 3), 0);
  // The split's boundary: each triangle of a quad face holds that face's smallest id.
  const TetTopology topo = buildTopology(m);
  for (const auto& b : topo.boundary) {
    const auto f = tetFace(m.tets[size_t(b.tet)], b.face);
    // Which cell face is it? Find the 4th coplanar vertex, if any.
    const glm::dvec3 a = m.points[size_t(f[0])];
    const glm::dvec3 nrm = glm::cross(m.points[size_t(f[1])] - a, m.points[size_t(f[2])] - a);
    int32_t quadMin = std::min({f[0], f[1], f[2]});
    bool quad = false;
    for (int32_t v = 0; v < n; ++v)
      if (v != f[0] && v != f[1] && v != f[2] && std::abs(glm::dot(nrm, m.points[size_t(v)] - a)) < 1e-12) {
        quad = true;
        quadMin = std::min(quadMin, v);
      }
    if (quad) {
      EXPECT_TRUE(f[0] == quadMin || f[1] == quadMin || f[2] == quadMin) << c.name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllCellTypes, CellSplit, testing::Combine(testing::Range(0, 6), testing::Range(0, 12)),
                         [](const auto& info) {
                           return std::string(cellCases()[size_t(std::get<0>(info.param))].name) + "_ids" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(CellSplit, MirroredHexIsReorientedAndCounted) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int32_t mirrored[8] = {0, 3, 2, 1, 4, 7, 6, 5};
  EXPECT_EQ(appendCellAsTets(CellType::Hexahedron, mirrored, m.points, m.tets, m.diagnostics), 6);
  EXPECT_EQ(m.diagnostics.inverted_cells, 1);
  EXPECT_NEAR(meshVolume(m), 1.0, 1e-12);
  EXPECT_GT(minTetVolume(m), 0.0);
}

TEST(CellSplit, HexWithACollapsedEdgeKeepsOnlyRealTets) {
  // Top edge 5-6 collapsed onto 4-7: the hex is a wedge of volume 1/2.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 1}, {0, 1, 1}, {0, 1, 1}};
  const int32_t ids[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const int kept = appendCellAsTets(CellType::Hexahedron, ids, m.points, m.tets, m.diagnostics);
  EXPECT_LT(kept, 6);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 6 - kept);
  EXPECT_EQ(m.diagnostics.degenerate_cells, 1);
  EXPECT_EQ(m.diagnostics.dropped_cells, 0);
  EXPECT_NEAR(meshVolume(m), 0.5, 1e-12);
  EXPECT_GT(minTetVolume(m), 1e-3);  // nothing flat kept
}

TEST(CellSplit, FlatTetIsDroppedWholly) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-14}};
  const int32_t ids[4] = {0, 1, 2, 3};
  EXPECT_EQ(appendCellAsTets(CellType::Tetra, ids, m.points, m.tets, m.diagnostics), 0);
  EXPECT_TRUE(m.tets.empty());
  EXPECT_EQ(m.diagnostics.dropped_cells, 1);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 1);
}

// A jittered n^3 block of hexes with randomly relabelled vertices, split cell
// by cell: conforming means every interior triangle is shared by exactly two
// tets and the boundary is exactly the 2 * 6n^2 triangles of the box faces.
TEST(CellSplit, MultiHexBlockStaysConformingUnderAnyVertexNumbering) {
  const int n = 4, np = (n + 1) * (n + 1) * (n + 1);
  for (unsigned seed = 0; seed < 5; ++seed) {
    std::mt19937 rng(seed);
    std::vector<int32_t> label(static_cast<size_t>(np));
    std::iota(label.begin(), label.end(), 0);
    std::shuffle(label.begin(), label.end(), rng);
    std::uniform_real_distribution<double> jitter(-0.15, 0.15);
    TetMesh m;
    m.points.resize(size_t(np));
    auto at = [&](int i, int j, int k) { return label[size_t(i + (n + 1) * (j + (n + 1) * k))]; };
    for (int k = 0; k <= n; ++k)
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          glm::dvec3 p(i, j, k);
          for (int a = 0; a < 3; ++a)  // interior points move; the box stays a box
            if (p[a] > 0 && p[a] < n) p[a] += jitter(rng);
          m.points[size_t(at(i, j, k))] = p;
        }
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const int32_t hex[8] = {at(i, j, k),     at(i + 1, j, k),     at(i + 1, j + 1, k),     at(i, j + 1, k),
                                  at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
          ASSERT_EQ(appendCellAsTets(CellType::Hexahedron, hex, m.points, m.tets, m.diagnostics), 6);
        }
    EXPECT_EQ(m.tets.size(), size_t(6 * n * n * n));
    EXPECT_GT(minTetVolume(m), 0.0);
    EXPECT_NEAR(meshVolume(m), double(n * n * n), 1e-9);
    EXPECT_EQ(test::facesSeen(m, 1), 12 * n * n);
    EXPECT_EQ(test::facesSeen(m, 3) + test::facesSeen(m, 4), 0);
    const TetTopology topo = buildTopology(m);
    EXPECT_EQ(topo.boundary.size(), size_t(12 * n * n));
    EXPECT_EQ(topo.nonmanifold_faces, 0);
  }
}

// Hex, wedge, pyramid and tet glued face to face (the file tests/data/mesh/mixed.vtk):
// the shared quads are split alike from both sides under any numbering.
TEST(CellSplit, MixedCellsShareTheirFacesConformingly) {
  const std::vector<glm::dvec3> pts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},     {0, 0, 1}, {1, 0, 1},
                                       {1, 1, 1}, {0, 1, 1}, {.5, .5, 1.5}, {2, 0, 0}, {2, 1, 0}, {.5, -.5, 1.5}};
  const std::vector<std::pair<CellType, std::vector<int32_t>>> cells = {
      {CellType::Hexahedron, {0, 1, 2, 3, 4, 5, 6, 7}},
      {CellType::Wedge, {1, 9, 5, 2, 10, 6}},
      {CellType::Pyramid, {4, 5, 6, 7, 8}},
      {CellType::Tetra, {4, 5, 8, 11}}};
  for (unsigned seed = 0; seed < 20; ++seed) {
    std::vector<int32_t> label(pts.size());
    std::iota(label.begin(), label.end(), 0);
    std::mt19937 rng(seed);
    std::shuffle(label.begin(), label.end(), rng);
    TetMesh m;
    m.points.resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) m.points[size_t(label[i])] = pts[i];
    for (const auto& [type, ids] : cells) {
      std::vector<int32_t> g;
      for (int32_t v : ids) g.push_back(label[size_t(v)]);
      appendCellAsTets(type, g, m.points, m.tets, m.diagnostics);
    }
    EXPECT_EQ(m.tets.size(), 12u);
    EXPECT_NEAR(meshVolume(m), 1.0 + 0.5 + 1.0 / 6.0 + 1.0 / 12.0, 1e-12);
    // Boundary: hex 4 quads, wedge 2 quads + 2 triangles, pyramid 3 triangles, tet 3.
    EXPECT_EQ(test::facesSeen(m, 1), 8 + 6 + 3 + 3);
    EXPECT_EQ(buildTopology(m).nonmanifold_faces, 0);
  }
}

TEST(StructuredGrid, BlankedCornersDropCellsAndSourcesFollowTheSplit) {
  const std::array<int, 3> dims{3, 2, 2};
  std::vector<glm::dvec3> pts;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) pts.push_back({i, j, k});
  std::vector<int32_t> blank(pts.size(), 1);
  TetMesh m;
  std::vector<int64_t> source;
  appendStructuredGridAsTets(dims, pts, blank, m.tets, m.diagnostics, source);
  EXPECT_EQ(m.tets.size(), 12u);
  EXPECT_EQ(source, (std::vector<int64_t>{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1}));
  blank[2] = 0;  // corner (2,0,0) belongs to cell 1 only
  blank[4] = -1; // negative iblank (overset boundary) is not blanked
  TetMesh b;
  source.clear();
  appendStructuredGridAsTets(dims, pts, blank, b.tets, b.diagnostics, source);
  EXPECT_EQ(b.tets.size(), 6u);
  EXPECT_EQ(b.diagnostics.dropped_cells, 1);
  EXPECT_EQ(source, std::vector<int64_t>(6, 0));
  b.points = pts;
  EXPECT_NEAR(meshVolume(b), 1.0, 1e-12);
}

TEST(StructuredGrid, CellFieldPerTetRepeatsEachCellsValues) {
  const MeshField perCell{"v", FieldLocation::Cell, 2, {1, 2, 3, 4}};
  const std::vector<int64_t> source{0, 0, 1};
  const MeshField f = cellFieldPerTet(perCell, source);
  EXPECT_EQ(f.values, (std::vector<double>{1, 2, 1, 2, 3, 4}));
  EXPECT_EQ(f.components, 2);
  EXPECT_EQ(f.location, FieldLocation::Cell);
}

}  // namespace
}  // namespace vkvr
