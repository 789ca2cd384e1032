#include "mesh/surface_builder.h"

#include <cmath>
#include <cstring>
#include <unordered_map>

#include "util/error.h"

namespace vkvr {

void SurfaceBuilder::addPoint(const glm::dvec3& p, size_t offset) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
    scanner_.fail(offset, "vertex " + std::to_string(points_.size()) + ": non-finite coordinate");
  points_.push_back(p);
}

void SurfaceBuilder::addPolygon(const int64_t* vertex, const int64_t* normal, size_t count, size_t offset) {
  if (count < 3)
    scanner_.fail(offset, "a face needs at least 3 vertices, this one has " + std::to_string(count));
  for (size_t k = 0; k < count; ++k) {
    if (vertex[k] < 0 || vertex[k] >= int64_t(points_.size()))
      scanner_.fail(offset, "vertex index " + std::to_string(vertex[k]) + " out of range [0, " +
                                std::to_string(points_.size()) + ")");
    if (normal && normal[k] >= int64_t(normals_.size()))
      scanner_.fail(offset, "normal index " + std::to_string(normal[k]) + " out of range [0, " +
                                std::to_string(normals_.size()) + ")");
    if (normalsMissing_.empty() && (!normal || normal[k] < 0))
      normalsMissing_ = "the face at " + scanner_.place(offset) + " has no normal at its corner " + std::to_string(k);
  }
  for (size_t k = 1; k + 1 < count; ++k) {
    triangles_.push_back({int32_t(vertex[0]), int32_t(vertex[k]), int32_t(vertex[k + 1])});
    if (normal) normalIds_.push_back({int32_t(normal[0]), int32_t(normal[k]), int32_t(normal[k + 1])});
    else normalIds_.push_back({-1, -1, -1});
  }
}

TriangleMesh SurfaceBuilder::finish() {
  if (triangles_.empty()) scanner_.fail(scanner_.size(), "the file holds no faces; expected a triangle mesh");
  TriangleMesh mesh;
  // Equal positions (bitwise; -0 and 0 alike) become one vertex.
  struct Key {
    double x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = 1469598103934665603ull;
      for (double v : {k.x, k.y, k.z}) {
        v = v == 0 ? 0.0 : v;
        uint64_t b;
        std::memcpy(&b, &v, 8);
        h = (h ^ b) * 1099511628211ull;
      }
      return size_t(h);
    }
  };
  std::unordered_map<Key, int32_t, Hash> first;
  std::vector<int32_t> merged(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    const glm::dvec3& p = points_[i];
    const auto [it, added] = first.try_emplace(Key{p.x, p.y, p.z}, int32_t(mesh.points.size()));
    if (added) mesh.points.push_back(p);
    merged[i] = it->second;
  }
  mesh.triangles.reserve(triangles_.size());
  for (const auto& t : triangles_) mesh.triangles.push_back({merged[size_t(t[0])], merged[size_t(t[1])], merged[size_t(t[2])]});
  if (normalsMissing_.empty()) {
    mesh.cornerNormals.reserve(triangles_.size());
    for (const auto& n : normalIds_)
      mesh.cornerNormals.push_back({normals_[size_t(n[0])], normals_[size_t(n[1])], normals_[size_t(n[2])]});
  } else {
    mesh.normalsMissing = normalsMissing_;
  }
  return mesh;
}

}  // namespace vkvr
