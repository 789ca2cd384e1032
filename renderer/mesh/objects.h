// The spec's derived and embedded objects, loaded once before any rendering
// (specs/README.md, "objects"): opaque triangle meshes placed in world space,
// and the fields whose level sets are isosurfaces (the renderers find the
// surface themselves: the exact integrator per ray, the projected-tetrahedra
// renderer per fragment in each linear tet, vk/object_pass.h). Loading
// also looks for what is surely a mistake but not an error, and says so in
// warnings: an isovalue outside the field's range (the surface is empty) and
// a mesh that neither meets the volume nor overlaps it in the image.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "mesh/triangle_mesh.h"
#include "spec/spec.h"

namespace vkvr {

struct OpaqueSurface {
  int object = 0;       // index into spec.objects
  TriangleMesh mesh;    // world space; cornerNormals present when vertexNormals
  glm::dvec3 color{1.0};
  bool shaded = false;  // lit (lighting model other than none and the object's "shaded")
  bool vertexNormals = false;
};

struct IsosurfaceField {
  int object = 0;
  std::vector<Volume> volumes;  // the field (a grid of the dataset, another of its fields, or a grid of its own)
  double value = 0.0, opacity = 1.0;
  glm::dvec3 color{1.0};
  bool shaded = false;
  bool empty = false;  // the value lies outside the field's range
};

struct SceneObjects {
  std::vector<OpaqueSurface> surfaces;
  std::vector<IsosurfaceField> isosurfaces;
  std::vector<std::string> warnings;  // "/objects/N: ..." lines
  bool empty() const { return surfaces.empty() && isosurfaces.empty(); }
};

// Reads every object's file (InputError for bad files, a mesh asked for
// vertex normals that its file lacks, ...); volumes are the dataset's
// (loadVolumes), for the warnings and as the field of an isosurface of a
// grid's own field (those of Volume::grid; a grid none of them came from is
// read again).
SceneObjects loadObjects(const Spec& spec, const std::vector<Volume>& volumes);

}  // namespace vkvr
