#include "boundary_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh_overlay.h"

namespace vkvr::harness {
namespace {

// Moller-Trumbore: the ray parameter of the triangle's crossing, NaN if none.
double crossing(const Ray& ray, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(ray.direction, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-300) return NAN;
  const glm::dvec3 s = ray.origin - a;
  const double u = glm::dot(s, p) / det;
  if (u < 0.0 || u > 1.0) return NAN;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(ray.direction, q) / det;
  if (v < 0.0 || u + v > 1.0) return NAN;
  return glm::dot(e2, q) / det;
}

struct Face {
  glm::dvec3 a, b, c;
  cv::Rect box;  // stored pixels whose sample points may fall inside
};

}  // namespace

BoundaryDepth boundaryDepth(const Camera& camera, const std::vector<Volume>& volumes) {
  const cv::Rect image(0, 0, camera.width(), camera.height());
  std::vector<Face> faces;
  const auto addFace = [&](const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
    Face face{a, b, c, {}};
    // Faces reaching behind the near plane project badly; their pixels are
    // left to the faces around them (the depth maps are a reference, not a render).
    if (std::min({camera.depth(face.a), camera.depth(face.b), camera.depth(face.c)}) <= camera.view().near) return;
    glm::dvec2 lo(HUGE_VAL), hi(-HUGE_VAL);
    for (const glm::dvec3& p : {face.a, face.b, face.c}) {
      const glm::dvec2 s = storedPixel(camera, camera.project(p));
      lo = glm::min(lo, s), hi = glm::max(hi, s);
    }
    face.box = cv::Rect(cv::Point(int(std::floor(lo.x)), int(std::floor(lo.y))),
                        cv::Point(int(std::ceil(hi.x)) + 1, int(std::ceil(hi.y)) + 1)) & image;
    if (!face.box.empty()) faces.push_back(face);
  };
  for (const Volume& volume : volumes) {
    if (volume.trilinear()) {
      // A lattice's boundary: its box (the first and last coordinate of each
      // axis) placed in the world, two triangles per side.
      const RegularGrid& g = *volume.lattice;
      glm::dvec3 corner[8];
      for (int c = 0; c < 8; ++c)
        corner[c] = glm::dvec3(volume.worldFromLattice * glm::dvec4((c & 1) ? g.coords[0].back() : g.coords[0].front(),
                                                                    (c & 2) ? g.coords[1].back() : g.coords[1].front(),
                                                                    (c & 4) ? g.coords[2].back() : g.coords[2].front(), 1.0));
      for (int axis = 0; axis < 3; ++axis)
        for (int side = 0; side < 2; ++side) {
          // The four corners with bit `axis` equal to `side`, in order around the face.
          const int u = 1 << ((axis + 1) % 3), w = 1 << ((axis + 2) % 3), base = side << axis;
          addFace(corner[base], corner[base | u], corner[base | u | w]);
          addFace(corner[base], corner[base | u | w], corner[base | w]);
        }
      continue;
    }
    const TetTopology topology =
        volume.topology.neighbor.size() == volume.mesh.tets.size() ? volume.topology : buildTopology(volume.mesh);
    for (const TetTopology::BoundaryFace& f : topology.boundary) {
      const auto v = tetFace(volume.mesh.tets[size_t(f.tet)], f.face);
      addFace(volume.mesh.points[size_t(v[0])], volume.mesh.points[size_t(v[1])], volume.mesh.points[size_t(v[2])]);
    }
  }
  // Each pixel's ray, once (faces' boxes overlap: a pixel is in several),
  // over the box that the faces' boxes cover.
  cv::Rect covered;
  for (const Face& face : faces) covered = covered.empty() ? face.box : (covered | face.box);
  std::vector<Ray> rays(size_t(covered.area()));
  cv::parallel_for_(cv::Range(0, covered.height), [&](const cv::Range& range) {
    for (int j = range.start; j < range.end; ++j)
      for (int i = 0; i < covered.width; ++i) {
        const glm::dvec2 s = camera.samplePosition(covered.x + i, covered.y + j);
        rays[size_t(j) * size_t(covered.width) + size_t(i)] = camera.rayThrough(s.x, s.y);
      }
  });
  // Faces in chunks, each with its own maps, merged afterwards.
  const int chunks = std::max(1, cv::getNumThreads());
  struct Maps {
    cv::Mat entryDepth, exitDepth, entryDistance, exitDistance;
  };
  std::vector<Maps> maps(static_cast<size_t>(chunks));
  cv::parallel_for_(cv::Range(0, chunks), [&](const cv::Range& range) {
    for (int k = range.start; k < range.end; ++k) {
      Maps& m = maps[size_t(k)];
      const float inf = std::numeric_limits<float>::infinity();
      m.entryDepth = cv::Mat(image.size(), CV_32F, cv::Scalar(inf));
      m.entryDistance = cv::Mat(image.size(), CV_32F, cv::Scalar(inf));
      m.exitDepth = cv::Mat(image.size(), CV_32F, cv::Scalar(-inf));
      m.exitDistance = cv::Mat(image.size(), CV_32F, cv::Scalar(-inf));
      for (size_t f = faces.size() * size_t(k) / size_t(chunks); f < faces.size() * size_t(k + 1) / size_t(chunks); ++f) {
        const Face& face = faces[f];
        for (int j = face.box.y; j < face.box.y + face.box.height; ++j)
          for (int i = face.box.x; i < face.box.x + face.box.width; ++i) {
            const Ray& ray = rays[size_t(j - covered.y) * size_t(covered.width) + size_t(i - covered.x)];
            const double t = crossing(ray, face.a, face.b, face.c);
            if (!(t >= ray.tMin && t <= ray.tMax)) continue;
            const float depth = float(camera.depth(ray.origin + t * ray.direction)), distance = float(t);
            float& ed = m.entryDepth.at<float>(j, i);
            if (depth < ed) ed = depth, m.entryDistance.at<float>(j, i) = distance;
            float& xd = m.exitDepth.at<float>(j, i);
            if (depth > xd) xd = depth, m.exitDistance.at<float>(j, i) = distance;
          }
      }
    }
  });
  BoundaryDepth out{maps[0].entryDepth, maps[0].exitDepth, maps[0].entryDistance, maps[0].exitDistance};
  for (size_t k = 1; k < maps.size(); ++k)
    for (int j = 0; j < image.height; ++j)
      for (int i = 0; i < image.width; ++i) {
        if (maps[k].entryDepth.at<float>(j, i) < out.entryDepth.at<float>(j, i))
          out.entryDepth.at<float>(j, i) = maps[k].entryDepth.at<float>(j, i),
          out.entryDistance.at<float>(j, i) = maps[k].entryDistance.at<float>(j, i);
        if (maps[k].exitDepth.at<float>(j, i) > out.exitDepth.at<float>(j, i))
          out.exitDepth.at<float>(j, i) = maps[k].exitDepth.at<float>(j, i),
          out.exitDistance.at<float>(j, i) = maps[k].exitDistance.at<float>(j, i);
      }
  for (cv::Mat* m : {&out.entryDepth, &out.exitDepth, &out.entryDistance, &out.exitDistance})
    for (int j = 0; j < m->rows; ++j)
      for (float& v : cv::Mat_<float>(m->row(j)))
        if (!std::isfinite(v)) v = NAN;
  return out;
}

}  // namespace vkvr::harness
