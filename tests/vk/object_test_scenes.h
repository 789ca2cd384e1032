// Objects for the Vulkan renderers' object tests (pt_objects_test.cpp,
// raymarch_objects_test.cpp): a sphere mesh placed in the scene and the
// lighting that lights the objects and the volume.
#pragma once

#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "mesh/objects.h"
#include "spec/spec.h"

namespace vkvr::test {

// The unit sphere (tests/data/surface: 80 triangles, with vertex normals)
// scaled by r about c.
inline OpaqueSurface sphere(double r, glm::dvec3 c, bool vertexNormals, bool shaded, glm::dvec3 color = {0.2, 0.9, 0.6}) {
  OpaqueSurface s;
  s.mesh = readSurface(std::string(VKVR_TEST_DATA) + "/surface/sphere_normals.off", "off");
  s.vertexNormals = vertexNormals;
  if (!vertexNormals) s.mesh.cornerNormals.clear();
  transformSurface(s.mesh, glm::scale(glm::translate(glm::dmat4(1.0), c), glm::dvec3(r)));
  s.color = color;
  s.shaded = shaded;
  return s;
}

// Phong, an ambient term, a directional light and a headlight.
inline LightingSpec objectLighting() {
  LightingSpec l;
  l.model = "phong";
  l.ambient = {0.2, 0.3, 0.4};
  l.material = {0.5, 0.7, 0.4, 10};
  l.lights = {{"directional", {0.3, -0.2, -1}, {1.0, 0.9, 0.8}}, {"headlight", {}, {0.4, 0.4, 0.4}}};
  return l;
}

}  // namespace vkvr::test
