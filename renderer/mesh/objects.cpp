#include "mesh/objects.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/derived_fields.h"
#include "util/error.h"

namespace vkvr {
namespace {

struct Box {
  glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void add(const glm::dvec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  bool empty() const { return !(lo.x <= hi.x); }
  bool meets(const Box& o) const {
    return lo.x <= o.hi.x && o.lo.x <= hi.x && lo.y <= o.hi.y && o.lo.y <= hi.y && lo.z <= o.hi.z && o.lo.z <= hi.z;
  }
  std::string text() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "[%g, %g] x [%g, %g] x [%g, %g]", lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
    return buf;
  }
};

Box volumeBox(const Volume& v) {
  Box b;
  if (v.trilinear()) {
    const RegularGrid& g = *v.lattice;
    for (int c = 0; c < 8; ++c) {
      const glm::dvec3 l((c & 1) ? g.coords[0].back() : g.coords[0].front(),
                         (c & 2) ? g.coords[1].back() : g.coords[1].front(),
                         (c & 4) ? g.coords[2].back() : g.coords[2].front());
      b.add(glm::dvec3(v.worldFromLattice * glm::dvec4(l, 1.0)));
    }
  } else {
    for (const glm::dvec3& p : v.mesh.points) b.add(p);
  }
  return b;
}

// The box's projection as a pixel rectangle (x0, y0, x1, y1), or nothing
// where part of it lies behind a perspective eye.
bool projectedRect(const Camera& camera, const Box& b, glm::dvec4& rect) {
  rect = glm::dvec4(INFINITY, INFINITY, -INFINITY, -INFINITY);
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
    if (camera.perspective() && !(camera.depth(p) > 0)) return false;
    const glm::dvec3 q = camera.project(p);
    rect = glm::dvec4(std::min(rect.x, q.x), std::min(rect.y, q.y), std::max(rect.z, q.x), std::max(rect.w, q.y));
  }
  return true;
}

bool rectsMeet(const glm::dvec4& a, const glm::dvec4& b) { return a.x <= b.z && b.x <= a.z && a.y <= b.w && b.y <= a.w; }

}  // namespace

SceneObjects loadObjects(const Spec& spec, const std::vector<Volume>& volumes) {
  SceneObjects out;
  const bool lit = spec.lighting.model != "none";
  const Camera camera(spec.view, spec.image);
  Box volume;
  for (const Volume& v : volumes) {
    const Box b = volumeBox(v);
    volume.add(b.lo);
    volume.add(b.hi);
  }
  for (size_t k = 0; k < spec.objects.size(); ++k) {
    const ObjectSpec& o = spec.objects[k];
    const std::string at = "/objects/" + std::to_string(k);
    if (o.type == "opaque_mesh") {
      OpaqueSurface s;
      s.object = int(k);
      s.color = o.color;
      s.shaded = lit && o.shaded;
      s.mesh = readSurface(o.path, o.format);
      s.vertexNormals = o.normals == "vertex";
      if (s.vertexNormals && s.mesh.cornerNormals.empty())
        throw InputError(spec.source.string(), at + "/normals",
                         "\"vertex\" needs the file's vertex normals, and " + o.path.string() + " gives none (" +
                             (o.format == "stl" ? std::string("STL holds facet normals only")
                                                : s.mesh.normalsMissing) +
                             "); use \"face\", each triangle's own normal");
      if (!s.vertexNormals) s.mesh.cornerNormals.clear();
      transformSurface(s.mesh, o.transform);
      Box box;
      for (const glm::dvec3& p : s.mesh.points) box.add(p);
      glm::dvec4 meshRect, volumeRect;
      const bool projected = projectedRect(camera, box, meshRect);
      if (projected && (meshRect.z < 0 || meshRect.w < 0 || meshRect.x > camera.width() || meshRect.y > camera.height()))
        out.warnings.push_back(at + ": the mesh (bounds " + box.text() + ") lies outside the view: it is not seen");
      else if (!volume.empty() && !box.meets(volume) && projected && projectedRect(camera, volume, volumeRect) &&
               !rectsMeet(meshRect, volumeRect))
        out.warnings.push_back(at + ": the mesh (bounds " + box.text() + ") neither meets the volume (bounds " +
                               volume.text() + ") nor overlaps it in the image, so it hides none of it and none of "
                               "it hides the mesh; check its transform");
      out.surfaces.push_back(std::move(s));
      continue;
    }
    // The parser allows only these; a spec built in code is held to the same.
    if (o.type != "isosurface")
      throw InputError(spec.source.string(), at + "/type",
                       "\"opaque_mesh\" or \"isosurface\", not \"" + o.type + "\"");
    if (!o.source && (o.grid < 0 || size_t(o.grid) >= spec.dataset.grids.size()))
      throw InputError(spec.source.string(), at + "/grid",
                       "the index of a dataset grid (0 to " + std::to_string(spec.dataset.grids.size()) +
                           " - 1) or a grid of its own; got " + std::to_string(o.grid));
    IsosurfaceField iso;
    iso.object = int(k);
    iso.value = o.value;
    iso.opacity = o.opacity;
    iso.color = o.color;
    iso.shaded = lit && o.shaded;
    if (o.source) {
      appendGridVolumes(spec, *o.source, at + "/grid", iso.volumes);
    } else {
      GridSpec g = spec.dataset.grids[size_t(o.grid)];
      if (o.field == g.field)  // the rendered field: the caller's volumes of that grid, not the file read again
        for (const Volume& v : volumes)
          if (v.grid == o.grid) iso.volumes.push_back(v);
      if (o.field != g.field) {
        g.field = o.field;
        g.derived.reset();
        if (!dependsOnGamma(o.field)) g.reader_options.erase("gamma");  // the rendered field's, not this one's
      }
      if (iso.volumes.empty()) appendGridVolumes(spec, g, "/dataset/grids/" + std::to_string(o.grid), iso.volumes);
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const Volume& v : iso.volumes)
      for (double s : v.scalar) lo = std::min(lo, s), hi = std::max(hi, s);
    if (!(iso.value >= lo && iso.value <= hi)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, ": the isovalue %g lies outside the range [%g, %g] of field '%s', so the surface "
                    "is empty", iso.value, lo, hi, o.field.c_str());
      out.warnings.push_back(at + buf);
      iso.empty = true;
      iso.volumes.clear();
    }
    out.isosurfaces.push_back(std::move(iso));
  }
  return out;
}

}  // namespace vkvr
