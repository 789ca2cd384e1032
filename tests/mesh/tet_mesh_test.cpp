#include "mesh/tet_mesh.h"

#include <random>

#include <gtest/gtest.h>

#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "mesh/tetrahedralize.h"

namespace vkvr {
namespace {

using test::faceCounts;

TEST(TetMesh, SignedVolumeOfTheUnitCornerTetIsOneSixth) {
  const glm::dvec3 o(0), x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_DOUBLE_EQ(signedVolume(o, x, y, z), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(signedVolume(o, y, x, z), -1.0 / 6.0);
  EXPECT_DOUBLE_EQ(signedVolume(o, 2.0 * x, 3.0 * y, z), 1.0);
}

TEST(TetMesh, TetFacesAreOppositeTheirVertexAndPointOutward) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<glm::dvec3> p(4);
    for (auto& q : p) q = {u(rng), u(rng), u(rng)};
    std::array<int32_t, 4> t{0, 1, 2, 3};
    if (signedVolume(p[0], p[1], p[2], p[3]) < 0) std::swap(t[2], t[3]);
    const glm::dvec3 centroid = (p[0] + p[1] + p[2] + p[3]) / 4.0;
    for (int k = 0; k < 4; ++k) {
      const auto f = tetFace(t, k);
      for (int32_t v : f) EXPECT_NE(v, t[size_t(k)]);
      const glm::dvec3 n = glm::cross(p[size_t(f[1])] - p[size_t(f[0])], p[size_t(f[2])] - p[size_t(f[0])]);
      EXPECT_GT(glm::dot(n, p[size_t(f[0])] - centroid), 0.0) << "face " << k << " points inward";
    }
  }
}

TEST(TetMesh, FindFieldByName) {
  TetMesh m;
  m.fields.push_back({"a", FieldLocation::Vertex, 1, {}});
  m.fields.push_back({"b", FieldLocation::Cell, 3, {}});
  ASSERT_NE(m.findField("b"), nullptr);
  EXPECT_EQ(m.findField("b")->components, 3);
  EXPECT_EQ(m.findField("c"), nullptr);
}

TEST(Topology, TwoTetsShareOneFaceAndHaveSixBoundaryFaces) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  m.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  ASSERT_GT(signedVolume(m.points[1], m.points[2], m.points[3], m.points[4]), 0);
  const TetTopology topo = buildTopology(m);
  EXPECT_EQ(topo.boundary.size(), 6u);
  EXPECT_EQ(topo.nonmanifold_faces, 0);
  // Face 0 of tet 0 is (1,2,3), opposite vertex 0; face 3 of tet 1 is (1,2,3), opposite vertex 4.
  EXPECT_EQ(topo.neighbor[0], (std::array<int32_t, 4>{1, -1, -1, -1}));
  EXPECT_EQ(topo.neighbor[1], (std::array<int32_t, 4>{-1, -1, -1, 0}));
  for (const auto& b : topo.boundary) EXPECT_EQ(topo.neighbor[size_t(b.tet)][size_t(b.face)], -1);
}

TEST(Topology, AFaceSharedByThreeTetsIsReportedNotLinked) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 2}};
  m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
  const TetTopology topo = buildTopology(m);
  EXPECT_EQ(topo.nonmanifold_faces, 1);
  ASSERT_EQ(topo.nonmanifold.size(), 3u);
  for (const auto& f : topo.nonmanifold) EXPECT_EQ(topo.neighbor[size_t(f.tet)][size_t(f.face)], -1);
  EXPECT_EQ(topo.boundary.size(), 9u);  // 3 tets x 3 other faces, none shared
}

TEST(Topology, OneHexSplitHasTwelveBoundaryTriangles) {
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int32_t ids[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  appendCellAsTets(CellType::Hexahedron, ids, m.points, m.tets, m.diagnostics);
  const TetTopology topo = buildTopology(m);
  EXPECT_EQ(topo.boundary.size(), 12u);
  EXPECT_EQ(topo.nonmanifold_faces, 0);
  // Every boundary face lies in a cube face (one coordinate constant) and points out of the cube.
  for (const auto& b : topo.boundary) {
    const auto f = tetFace(m.tets[size_t(b.tet)], b.face);
    const glm::dvec3 a = m.points[size_t(f[0])], n = glm::cross(m.points[size_t(f[1])] - a, m.points[size_t(f[2])] - a);
    EXPECT_GT(glm::dot(n, (a + m.points[size_t(f[1])] + m.points[size_t(f[2])]) / 3.0 - glm::dvec3(0.5)), 0);
  }
}

TEST(Topology, SpxBoundaryMatchesAnIndependentFaceCount) {
  const auto file = test::sharedData("spx/spx.vtk");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data at " << file;
  const TetMesh m = toTetMesh(readVtkLegacy(file));
  const TetTopology topo = buildTopology(m);
  EXPECT_EQ(int64_t(topo.boundary.size()), test::facesSeen(m, 1));
  EXPECT_EQ(topo.boundary.size(), 2760u);  // also counted with a Python script over the raw CELLS
  EXPECT_EQ(topo.nonmanifold_faces, 0);
  // Neighbour links are symmetric and every interior face is linked once from each side.
  int64_t linked = 0;
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (int k = 0; k < 4; ++k)
      if (const int32_t n = topo.neighbor[t][size_t(k)]; n >= 0) {
        ++linked;
        const auto& back = topo.neighbor[size_t(n)];
        EXPECT_NE(std::find(back.begin(), back.end(), int32_t(t)), back.end());
      }
  EXPECT_EQ(linked, 2 * test::facesSeen(m, 2));
}

}  // namespace
}  // namespace vkvr
