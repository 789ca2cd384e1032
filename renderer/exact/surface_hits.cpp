#include "exact/surface_hits.h"

#include <algorithm>

namespace vkvr {

std::vector<std::array<glm::dvec3, 3>> SurfaceHits::corners(const TriangleMesh& mesh) {
  std::vector<std::array<glm::dvec3, 3>> c;
  c.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles)
    c.push_back({mesh.points[size_t(t[0])], mesh.points[size_t(t[1])], mesh.points[size_t(t[2])]});
  return c;
}

SurfaceHits::SurfaceHits(const TriangleMesh& mesh, const Camera& camera) : mesh_(mesh), bins_(camera, corners(mesh)) {}

bool SurfaceHits::nearest(const Ray& ray, double px, double py, double tMin, double tEnd, Hit& hit) const {
  const glm::dvec3 d = ray.direction;
  bool found = false;
  bins_.forEach(px, py, [&](int32_t f) {
    const auto& tri = mesh_.triangles[size_t(f)];
    // Corners in ascending id order (slot k of the sorted order is corner order[k]).
    int order[3] = {0, 1, 2};
    if (tri[order[1]] < tri[order[0]]) std::swap(order[0], order[1]);
    if (tri[order[2]] < tri[order[1]]) std::swap(order[1], order[2]);
    if (tri[order[1]] < tri[order[0]]) std::swap(order[0], order[1]);
    glm::dvec3 q[3];
    for (int k = 0; k < 3; ++k) q[k] = mesh_.points[size_t(tri[order[k]])] - ray.origin;
    // Weight of each sorted corner: the ray's side of the opposite edge, lower id first.
    const double w0 = glm::dot(d, glm::cross(q[1], q[2]));
    const double w1 = -glm::dot(d, glm::cross(q[0], q[2]));
    const double w2 = glm::dot(d, glm::cross(q[0], q[1]));
    const double sum = w0 + w1 + w2;
    if (sum == 0 || !((w0 >= 0 && w1 >= 0 && w2 >= 0) || (w0 <= 0 && w1 <= 0 && w2 <= 0))) return;
    const double t = (w0 * glm::dot(q[0], d) + w1 * glm::dot(q[1], d) + w2 * glm::dot(q[2], d)) / sum;
    if (!(t >= tMin && t < tEnd)) return;
    if (found && (t > hit.t || (t == hit.t && f > hit.triangle))) return;
    found = true;
    hit.t = t;
    hit.triangle = f;
    const double w[3] = {w0 / sum, w1 / sum, w2 / sum};
    for (int k = 0; k < 3; ++k) hit.weight[order[k]] = w[k];
  });
  return found;
}

}  // namespace vkvr
