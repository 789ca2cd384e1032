#include "mesh/triangle_mesh.h"

#include "util/error.h"

namespace vkvr {

TriangleMesh readSurface(const std::filesystem::path& file, const std::string& format) {
  if (format == "off") return readOffSurface(file);
  if (format == "ply") return readPly(file);
  if (format == "obj") return readObj(file);
  if (format == "stl") return readStl(file);
  throw InputError(file.string(), "", "unknown surface format '" + format + "' (expected off, ply, obj or stl)");
}

void transformSurface(TriangleMesh& mesh, const glm::dmat4& m) {
  if (m == glm::dmat4(1.0)) return;
  for (glm::dvec3& p : mesh.points) p = glm::dvec3(m * glm::dvec4(p, 1.0));
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(m)));
  for (auto& corners : mesh.cornerNormals)
    for (glm::dvec3& n : corners) {
      const glm::dvec3 t = normalMatrix * n;
      const double len = glm::length(t);
      n = len > 0 ? t / len : t;
    }
  if (glm::determinant(glm::dmat3(m)) < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
    for (auto& c : mesh.cornerNormals) std::swap(c[1], c[2]);
  }
}

glm::dvec3 faceNormal(const TriangleMesh& mesh, size_t t) {
  const auto& v = mesh.triangles[t];
  const glm::dvec3 a = mesh.points[size_t(v[0])];
  return glm::cross(mesh.points[size_t(v[1])] - a, mesh.points[size_t(v[2])] - a);
}

}  // namespace vkvr
