// Where a ray first meets an opaque triangle mesh: exact and watertight, as
// the tet walk's face tests are (ray_walk.h). Each triangle's vertices are
// taken in ascending id order and the ray's side of each edge is
// dot(d, (p - o) x (q - o)) with the lower id first, so an edge shared by two
// triangles gives both the same number: a ray through an edge or a vertex
// hits at least one of the triangles around it and is never lost. The hit is
// where all three signs agree (ties, zeros, included); its point is the
// convex combination of the corners with those signed values as weights.
// Among hits at the same t the lowest triangle index wins. Candidates come
// from a screen grid (screen_bins.h).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "exact/screen_bins.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {

class SurfaceHits {
 public:
  SurfaceHits(const TriangleMesh& mesh, const Camera& camera);

  struct Hit {
    double t = 0.0;
    int32_t triangle = -1;
    glm::dvec3 weight{0.0};  // barycentric weights of the triangle's corners 0, 1, 2 (sum 1)
  };
  // The nearest hit with tMin <= t < tEnd of the ray through continuous
  // image position (px, py); false if none.
  bool nearest(const Ray& ray, double px, double py, double tMin, double tEnd, Hit& hit) const;

 private:
  static std::vector<std::array<glm::dvec3, 3>> corners(const TriangleMesh& mesh);
  const TriangleMesh& mesh_;
  ScreenBins bins_;
};

}  // namespace vkvr
