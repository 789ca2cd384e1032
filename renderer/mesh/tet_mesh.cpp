#include "mesh/tet_mesh.h"

#include <algorithm>
#include <numeric>

namespace vkvr {

const MeshField* TetMesh::findField(const std::string& name) const {
  for (const MeshField& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

double signedVolume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
  return glm::dot(glm::cross(b - a, c - a), d - a) / 6.0;
}

std::array<int32_t, 3> tetFace(const std::array<int32_t, 4>& tet, int k) {
  // For a positive tet (0,1,2,3) these orderings have outward normals.
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  return {tet[kFace[k][0]], tet[kFace[k][1]], tet[kFace[k][2]]};
}

TetTopology buildTopology(const TetMesh& mesh) {
  // Faces are keyed by their sorted vertex triple. The smallest vertex is a
  // perfect hash into per-vertex buckets (counting sort); each bucket is small
  // and is sorted by the other two vertices, so equal faces become neighbours.
  const size_t nt = mesh.tets.size();
  TetTopology topo;
  topo.neighbor.assign(nt, {-1, -1, -1, -1});

  int32_t maxVertex = -1;
  for (const auto& t : mesh.tets)
    for (int32_t v : t) maxVertex = std::max(maxVertex, v);
  std::vector<int64_t> start(size_t(maxVertex) + 2, 0);

  struct Entry {
    int32_t b, c;
    int32_t tetFace;  // tet * 4 + k
  };
  auto sortedFace = [&](size_t t, int k) {
    std::array<int32_t, 3> f = tetFace(mesh.tets[t], k);
    std::sort(f.begin(), f.end());
    return f;
  };
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) ++start[size_t(sortedFace(t, k)[0]) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<Entry> entries(nt * 4);
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) {
      const auto f = sortedFace(t, k);
      entries[size_t(fill[size_t(f[0])]++)] = {f[1], f[2], int32_t(t * 4 + size_t(k))};
    }

  for (size_t v = 0; v + 1 < start.size(); ++v) {
    auto first = entries.begin() + start[v], last = entries.begin() + start[v + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) {
      return x.b != y.b ? x.b < y.b : x.c != y.c ? x.c < y.c : x.tetFace < y.tetFace;
    });
    for (auto run = first; run != last;) {
      auto end = run + 1;
      while (end != last && end->b == run->b && end->c == run->c) ++end;
      const auto count = end - run;
      auto asFace = [](const Entry& e) {
        return TetTopology::BoundaryFace{e.tetFace / 4, int8_t(e.tetFace % 4)};
      };
      if (count == 1) {
        topo.boundary.push_back(asFace(*run));
      } else if (count == 2) {
        topo.neighbor[size_t(run[0].tetFace / 4)][size_t(run[0].tetFace % 4)] = run[1].tetFace / 4;
        topo.neighbor[size_t(run[1].tetFace / 4)][size_t(run[1].tetFace % 4)] = run[0].tetFace / 4;
      } else {
        // Shared by more than two tets: no neighbour is right, so none is linked.
        ++topo.nonmanifold_faces;
        for (auto e = run; e != end; ++e) topo.nonmanifold.push_back(asFace(*e));
      }
      run = end;
    }
  }
  return topo;
}

std::vector<glm::dvec3> tetGradients(const TetMesh& mesh, const std::vector<double>& s) {
  std::vector<glm::dvec3> g(mesh.tets.size());
  for (size_t t = 0; t < mesh.tets.size(); ++t) {
    const auto& v = mesh.tets[t];
    const glm::dvec3 p0 = mesh.points[size_t(v[0])];
    // Rows of m are the edges from corner 0: m g = (s_k - s_0).
    const glm::dmat3 edges(mesh.points[size_t(v[1])] - p0, mesh.points[size_t(v[2])] - p0, mesh.points[size_t(v[3])] - p0);
    const glm::dvec3 ds(s[size_t(v[1])] - s[size_t(v[0])], s[size_t(v[2])] - s[size_t(v[0])], s[size_t(v[3])] - s[size_t(v[0])]);
    g[t] = glm::inverse(glm::transpose(edges)) * ds;
  }
  return g;
}

}  // namespace vkvr
