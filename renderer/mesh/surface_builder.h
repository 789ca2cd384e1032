// What the surface readers (OFF, PLY, OBJ, STL) share: polygons gathered
// into triangles, vertices of equal position merged, normals kept per
// triangle corner, and the checks every file gets (triangle_mesh.h).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/scanner.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {

class SurfaceBuilder {
 public:
  explicit SurfaceBuilder(const Scanner& scanner) : scanner_(scanner) {}

  // A vertex; non-finite coordinates are refused at offset.
  void addPoint(const glm::dvec3& p, size_t offset);
  // A normal, referred to by its index (OFF, PLY: the vertex's; OBJ: vn's).
  void addNormal(const glm::dvec3& n) { normals_.push_back(n); }
  size_t pointCount() const { return points_.size(); }
  size_t normalCount() const { return normals_.size(); }

  // A polygon of count >= 3 corners (vertex indices, 0-based, checked here),
  // with each corner's normal index, or -1 (normal may be null: none). Fans
  // from the first corner. offset: where the polygon is, for messages.
  void addPolygon(const int64_t* vertex, const int64_t* normal, size_t count, size_t offset);

  // The mesh, vertices of exactly equal position merged; InputError if it
  // has no triangle.
  TriangleMesh finish();

 private:
  const Scanner& scanner_;
  std::vector<glm::dvec3> points_, normals_;
  std::vector<std::array<int32_t, 3>> triangles_;
  std::vector<std::array<int32_t, 3>> normalIds_;
  std::string normalsMissing_;
};

}  // namespace vkvr
