#include "marching_tetrahedra.h"

#include <array>

#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

class Marcher {
 public:
  Marcher(double value, TriangleMesh& out) : value_(value), out_(out) {}

  // One tet: its corners' ids (any numbering in which a shared corner has
  // one id: they fix each edge's order), positions and values.
  void tet(const std::array<int64_t, 4>& id, const std::array<glm::dvec3, 4>& p, const std::array<double, 4>& s) {
    std::array<bool, 4> above;
    int n = 0;
    for (int k = 0; k < 4; ++k) n += (above[k] = s[k] >= value_);
    if (n == 0 || n == 4) return;
    const auto cross = [&](int a, int b) {
      if (id[b] < id[a]) std::swap(a, b);
      const double t = (value_ - s[a]) / (s[b] - s[a]);
      return p[a] + t * (p[b] - p[a]);
    };
    int up = 0;  // a corner above: the normal points away from it
    while (!above[up]) ++up;
    if (n == 2) {
      int a = -1, b = -1, c = -1, d = -1;  // a, b above; c, d below
      for (int k = 0; k < 4; ++k) (above[k] ? (a < 0 ? a : b) : (c < 0 ? c : d)) = k;
      // The quadrilateral's corners in order around it: ac, ad, bd, bc.
      const glm::dvec3 q[4] = {cross(a, c), cross(a, d), cross(b, d), cross(b, c)};
      triangle(q[0], q[1], q[2], p[up]);
      triangle(q[0], q[2], q[3], p[up]);
    } else {
      int odd = 0;  // the corner alone on its side
      while ((above[odd] ? n : 4 - n) != 1) ++odd;
      int o[3], m = 0;
      for (int k = 0; k < 4; ++k)
        if (k != odd) o[m++] = k;
      triangle(cross(odd, o[0]), cross(odd, o[1]), cross(odd, o[2]), p[up]);
    }
  }

 private:
  void triangle(const glm::dvec3& a, glm::dvec3 b, glm::dvec3 c, const glm::dvec3& aboveCorner) {
    const glm::dvec3 normal = glm::cross(b - a, c - a);
    if (normal == glm::dvec3(0.0)) return;  // corners at a vertex exactly at the value
    if (glm::dot(normal, aboveCorner - a) > 0.0) std::swap(b, c);
    const auto base = int32_t(out_.points.size());
    out_.points.insert(out_.points.end(), {a, b, c});
    out_.triangles.push_back({base, base + 1, base + 2});
  }

  double value_;
  TriangleMesh& out_;
};

}  // namespace

TriangleMesh marchingTetrahedra(const Volume& volume, double value) {
  if (volume.location != FieldLocation::Vertex)
    throw InputError("", volume.field, "an isosurface needs vertex data; this field is per cell");
  TriangleMesh out;
  Marcher march(value, out);
  if (!volume.trilinear()) {
    const auto& points = volume.mesh.points;
    for (const auto& t : volume.mesh.tets)
      march.tet({t[0], t[1], t[2], t[3]}, {points[t[0]], points[t[1]], points[t[2]], points[t[3]]},
                {volume.scalar[t[0]], volume.scalar[t[1]], volume.scalar[t[2]], volume.scalar[t[3]]});
    return out;
  }
  // Each cell as tets by the rule of tetrahedralize.h, which depends only on
  // the order of its corners' global ids: corner (di, dj, dk) has rank
  // di + 2 dj + 4 dk in that order, so ranks stand in for the ids.
  const RegularGrid& grid = *volume.lattice;
  const auto [nx, ny, nz] = grid.dims;
  static constexpr int32_t kHexByRank[8] = {0, 1, 3, 2, 4, 5, 7, 6};  // VTK hexahedron order, as ranks
  std::vector<glm::dvec3> corner(8);
  std::vector<std::array<int32_t, 4>> tets;
  MeshDiagnostics diagnostics;
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        std::array<double, 8> s;
        std::array<int64_t, 8> id;
        int above = 0;
        for (int r = 0; r < 8; ++r) {
          const int di = r & 1, dj = (r >> 1) & 1, dk = r >> 2;
          id[size_t(r)] = (i + di) + int64_t(nx) * ((j + dj) + int64_t(ny) * (k + dk));
          s[size_t(r)] = volume.scalar[size_t(id[size_t(r)])];
          above += s[size_t(r)] >= value;
        }
        if (above == 0 || above == 8) continue;
        for (int r = 0; r < 8; ++r)
          corner[size_t(r)] = glm::dvec3(volume.worldFromLattice *
                                         glm::dvec4(grid.latticePoint(i + (r & 1), j + ((r >> 1) & 1), k + (r >> 2)), 1.0));
        tets.clear();
        appendCellAsTets(CellType::Hexahedron, kHexByRank, corner, tets, diagnostics);
        for (const auto& t : tets)
          march.tet({id[size_t(t[0])], id[size_t(t[1])], id[size_t(t[2])], id[size_t(t[3])]},
                    {corner[size_t(t[0])], corner[size_t(t[1])], corner[size_t(t[2])], corner[size_t(t[3])]},
                    {s[size_t(t[0])], s[size_t(t[1])], s[size_t(t[2])], s[size_t(t[3])]});
      }
  return out;
}

}  // namespace vkvr
