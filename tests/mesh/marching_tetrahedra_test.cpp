// marchingTetrahedra against fields whose level sets are known: a linear
// field (the surface is its plane exactly, on tets and on a lattice), a
// sphere (radius within the split's interpolation error, closed and
// watertight, normals towards the centre: along -grad s, s = |x|^2 growing
// outwards), placement by the lattice's transform (a mirror included), and
// the empty and per-cell cases.
#include "mesh/marching_tetrahedra.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

// A lattice of n^3 samples over [lo, hi]^3, placed by m, with s = f(world point).
template <class F>
Volume latticeVolume(int n, double lo, double hi, const glm::dmat4& m, F f) {
  RegularGrid g;
  for (int a = 0; a < 3; ++a) {
    g.dims[size_t(a)] = n;
    for (int i = 0; i < n; ++i) g.coords[size_t(a)].push_back(lo + (hi - lo) * i / (n - 1));
  }
  Volume v;
  v.lattice = g;
  v.worldFromLattice = m;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        v.scalar.push_back(f(glm::dvec3(m * glm::dvec4(g.latticePoint(i, j, k), 1.0))));
  return v;
}

// The same samples as tets (the linear interpolation of the lattice).
Volume asTets(const Volume& lattice) {
  Volume v;
  const RegularGrid& g = *lattice.lattice;
  std::vector<glm::dvec3> points;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i)
        points.push_back(glm::dvec3(lattice.worldFromLattice * glm::dvec4(g.latticePoint(i, j, k), 1.0)));
  appendStructuredGridAsTets(g.dims, points, {}, v.mesh.tets, v.mesh.diagnostics);
  v.mesh.points = points;
  v.scalar = lattice.scalar;
  return v;
}

double area(const TriangleMesh& m) {
  double a = 0.0;
  for (size_t t = 0; t < m.triangles.size(); ++t) a += 0.5 * glm::length(faceNormal(m, t));
  return a;
}

// Edges (as corner positions, ordered) and how many triangles use each.
std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> edgeUses(const TriangleMesh& m) {
  std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> uses;
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) {
      const glm::dvec3 &a = m.points[size_t(t[size_t(e)])], &b = m.points[size_t(t[size_t((e + 1) % 3)])];
      std::array<double, 3> pa{a.x, a.y, a.z}, pb{b.x, b.y, b.z};
      if (pb < pa) std::swap(pa, pb);
      ++uses[{pa, pb}];
    }
  return uses;
}

TEST(MarchingTetrahedra, ALinearFieldGivesItsPlaneExactlyOnTetsAndOnALattice) {
  const glm::dvec3 g(0.3, -0.5, 0.8);  // s = g . x, oblique to every face of the split
  const double value = 0.17;
  const Volume lattice = latticeVolume(6, -1.0, 1.0, glm::dmat4(1.0), [&](const glm::dvec3& p) { return glm::dot(g, p); });
  for (const Volume& v : {lattice, asTets(lattice)}) {
    const TriangleMesh m = marchingTetrahedra(v, value);
    ASSERT_GT(m.triangles.size(), 20u);
    for (const glm::dvec3& p : m.points) EXPECT_NEAR(glm::dot(g, p), value, 1e-14);
    for (size_t t = 0; t < m.triangles.size(); ++t)
      EXPECT_NEAR(glm::dot(glm::normalize(faceNormal(m, t)), -glm::normalize(g)), 1.0, 1e-9)
          << "triangle " << t << ": wound along -grad s";
  }
  // An axis plane's section of the cube [-1, 1]^3 has area 4.
  const Volume z = latticeVolume(6, -1.0, 1.0, glm::dmat4(1.0), [](const glm::dvec3& p) { return p.z; });
  for (const Volume& v : {z, asTets(z)}) EXPECT_NEAR(area(marchingTetrahedra(v, value)), 4.0, 1e-12);
}

TEST(MarchingTetrahedra, ASphereIsClosedWatertightAndWithinTheSplitsError) {
  // s = |x|^2 on [-1, 1]^3, v = 0.36: the sphere of radius 0.6. On an edge
  // of length L the linear interpolant exceeds s by at most L^2/4 (s'' = 2
  // along it), so at a crossing r^2 - L^2/4 <= |p|^2 <= r^2; the longest
  // edges of the split are the cells' body diagonals, L^2 = 3 h^2.
  const int n = 21;
  const double h = 2.0 / (n - 1), r = 0.6;
  const Volume v = latticeVolume(n, -1.0, 1.0, glm::dmat4(1.0), [](const glm::dvec3& p) { return glm::dot(p, p); });
  const TriangleMesh m = marchingTetrahedra(v, r * r);
  ASSERT_GT(m.triangles.size(), 500u);
  const double inner = std::sqrt(r * r - 3.0 * h * h / 4.0);
  for (const glm::dvec3& p : m.points) {
    EXPECT_LE(glm::length(p), r + 1e-14);
    EXPECT_GE(glm::length(p), inner - 1e-14);
  }
  // Wound inwards (along -grad s; per triangle it is the tet's linear
  // gradient, not quite radial): the enclosed volume by the divergence
  // theorem, sum a . (b x c) / 6, is minus the ball's.
  double enclosed = 0.0;
  for (const auto& tri : m.triangles)
    enclosed += glm::dot(m.points[size_t(tri[0])], glm::cross(m.points[size_t(tri[1])], m.points[size_t(tri[2])])) / 6.0;
  EXPECT_NEAR(enclosed, -4.0 / 3.0 * M_PI * r * r * r, 0.03 * 4.0 / 3.0 * M_PI * r * r * r);
  for (const auto& [edge, count] : edgeUses(m)) ASSERT_EQ(count, 2) << "every edge shared by exactly two triangles";
  EXPECT_NEAR(area(m), 4.0 * M_PI * r * r, 0.02 * 4.0 * M_PI * r * r);
}

TEST(MarchingTetrahedra, TheLatticesPlacementAppliesAMirrorIncluded) {
  // s = x_lattice (the first lattice coordinate): the plane x_lattice = 0.25,
  // placed by a translation, a scale and a mirror of y.
  glm::dmat4 m(1.0);
  m[0][0] = 2.0, m[1][1] = -1.0, m[3] = glm::dvec4(5.0, 1.0, -3.0, 1.0);
  const Volume v = latticeVolume(5, 0.0, 1.0, m, [](const glm::dvec3& p) { return (p.x - 5.0) / 2.0; });
  const TriangleMesh t = marchingTetrahedra(v, 0.25);
  ASSERT_FALSE(t.triangles.empty());
  for (const glm::dvec3& p : t.points) {
    EXPECT_NEAR(p.x, 5.5, 1e-14);
    EXPECT_GE(p.y, 0.0 - 1e-14);
    EXPECT_LE(p.y, 1.0 + 1e-14);
  }
  EXPECT_NEAR(area(t), 1.0, 1e-12);  // y spans [0, 1] (mirrored from [0, -1] and shifted), z [-3, -2]
  for (size_t k = 0; k < t.triangles.size(); ++k) EXPECT_LT(faceNormal(t, k).x, 0.0);
}

TEST(MarchingTetrahedra, NothingWhereTheFieldMissesTheValueAndCellDataRefused) {
  const Volume v = latticeVolume(4, 0.0, 1.0, glm::dmat4(1.0), [](const glm::dvec3& p) { return p.x + p.y; });
  EXPECT_TRUE(marchingTetrahedra(v, 2.5).triangles.empty());
  EXPECT_TRUE(marchingTetrahedra(v, -0.5).triangles.empty());
  // Values at lattice points (s = 1 runs through corners): no degenerate triangle.
  const TriangleMesh atCorners = marchingTetrahedra(v, 1.0);
  ASSERT_FALSE(atCorners.triangles.empty());
  for (size_t t = 0; t < atCorners.triangles.size(); ++t) EXPECT_GT(glm::length(faceNormal(atCorners, t)), 0.0);
  Volume cells = asTets(v);
  cells.location = FieldLocation::Cell;
  EXPECT_THROW(marchingTetrahedra(cells, 1.0), InputError);
}

}  // namespace
}  // namespace vkvr
