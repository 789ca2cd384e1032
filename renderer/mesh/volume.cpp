// loadVolumes: from the spec's grids to world-space tet meshes (or, for
// trilinear interpolation, placed lattices) with their scalar chosen, in the
// order the spec states them: read, transform, mirror, pick the field, check
// it, build the face adjacency.
#include <algorithm>
#include <charconv>
#include <cmath>

#include "mesh/derived_fields.h"
#include "mesh/readers.h"
#include "mesh/tet_mesh.h"
#include "util/error.h"

namespace vkvr {
namespace {

void flip(std::array<int32_t, 4>& t) { std::swap(t[2], t[3]); }

// world = M * (p, 1), divided by w.
void applyTransform(TetMesh& mesh, const glm::dmat4& m, const std::string& file) {
  if (m == glm::dmat4(1.0)) return;
  const double det = glm::determinant(glm::dmat3(m));
  if (!std::isfinite(det) || det == 0.0) throw InputError(file, "transform", "the transform is singular");
  for (glm::dvec3& p : mesh.points) {
    const glm::dvec4 q = m * glm::dvec4(p, 1.0);
    if (!(std::abs(q.w) > 0.0) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
      throw InputError(file, "transform", "the transform maps a point to infinity");
    p = glm::dvec3(q) / q.w;
  }
  // A reflection turns every tet inside out.
  if (det < 0)
    for (auto& t : mesh.tets) flip(t);
}

// Appends the mirror image of everything so far in the plane axis = offset.
// Points on the plane are shared by both halves, so the seam stays interior.
void applyMirror(TetMesh& mesh, const MirrorSpec& mirror) {
  const size_t np = mesh.points.size(), nt = mesh.tets.size();
  double lo = INFINITY, hi = -INFINITY;
  for (const glm::dvec3& p : mesh.points) {
    lo = std::min(lo, p[mirror.axis]);
    hi = std::max(hi, p[mirror.axis]);
  }
  const double onPlane = 1e-12 * std::max({hi - lo, std::abs(hi), std::abs(lo), std::abs(mirror.offset)});
  std::vector<int32_t> image(np);
  std::vector<size_t> copied;  // original index of each appended point
  for (size_t i = 0; i < np; ++i) {
    glm::dvec3 p = mesh.points[i];
    if (std::abs(p[mirror.axis] - mirror.offset) <= onPlane) {
      image[i] = int32_t(i);
      continue;
    }
    p[mirror.axis] = 2.0 * mirror.offset - p[mirror.axis];
    image[i] = int32_t(mesh.points.size());
    mesh.points.push_back(p);
    copied.push_back(i);
  }
  mesh.tets.reserve(2 * nt);
  for (size_t t = 0; t < nt; ++t) {
    std::array<int32_t, 4> m = mesh.tets[t];
    for (int32_t& v : m) v = image[size_t(v)];
    flip(m);
    mesh.tets.push_back(m);
  }
  // Field values are copied unchanged (vector components are not reflected).
  for (MeshField& f : mesh.fields) {
    const size_t k = size_t(f.components);
    if (f.location == FieldLocation::Vertex) {
      f.values.reserve(f.values.size() + copied.size() * k);
      for (size_t i : copied)
        for (size_t c = 0; c < k; ++c) f.values.push_back(f.values[i * k + c]);
    } else {
      f.values.reserve(2 * nt * k);
      for (size_t i = 0; i < nt * k; ++i) f.values.push_back(f.values[i]);
    }
  }
}

std::string locationName(FieldLocation l) { return l == FieldLocation::Vertex ? "vertex" : "cell"; }

std::string availableFields(const std::vector<MeshField>& fields) {
  std::string s;
  for (const MeshField& f : fields) {
    s += (s.empty() ? "" : ", ") + f.name + " (" + locationName(f.location);
    if (f.components > 1) s += ", " + std::to_string(f.components) + " components: use " + f.name + "[0.." +
                               std::to_string(f.components - 1) + "]";
    s += ")";
  }
  return s.empty() ? "none" : s;
}

// "name" or "name[k]" (component k of a vector field).
std::vector<double> pickScalar(const std::vector<MeshField>& fields, const GridSpec& grid, const std::string& wanted) {
  const std::string file = grid.path.string();
  std::string name = wanted;
  int component = -1;
  if (const size_t open = wanted.rfind('['); open != std::string::npos && wanted.back() == ']') {
    name = wanted.substr(0, open);
    const std::string idx = wanted.substr(open + 1, wanted.size() - open - 2);
    const auto [end, ec] = std::from_chars(idx.data(), idx.data() + idx.size(), component);
    if (ec != std::errc() || end != idx.data() + idx.size() || component < 0)
      throw InputError(file, "field '" + wanted + "'", "expected name[component], component an integer >= 0");
  }
  const MeshField* found = nullptr;
  const MeshField* other = nullptr;
  for (const MeshField& f : fields) {
    if (f.name != name) continue;
    if (f.location == grid.location) {
      if (!found) found = &f;
    } else if (!other) {
      other = &f;
    }
  }
  if (!found) {
    if (other)
      throw InputError(file, "field '" + name + "'", "is " + locationName(other->location) +
                                                         " data, but the spec asks for location \"" +
                                                         locationName(grid.location) + "\"");
    throw InputError(file, "field '" + name + "'", "not in the file; available: " + availableFields(fields));
  }
  const size_t k = size_t(found->components);
  if (component < 0 && k > 1)
    throw InputError(file, "field '" + name + "'", "has " + std::to_string(k) +
                                                       " components; name one, e.g. \"" + name + "[0]\"");
  if (component >= int(k))
    throw InputError(file, "field '" + wanted + "'", "component out of range: the field has " + std::to_string(k));
  const size_t c = component < 0 ? 0 : size_t(component);
  std::vector<double> out(found->values.size() / k);
  for (size_t i = 0; i < out.size(); ++i) out[i] = found->values[i * k + c];
  return out;
}

// The volume's scalar: the field picked, its non-finite values refused or
// replaced as the spec says.
void pickCheckedScalar(Volume& v, const std::vector<MeshField>& fields, const GridSpec& grid,
                       MeshDiagnostics& diag) {
  const std::string file = grid.path.string();
  v.field = grid.derived ? *grid.derived : grid.field;
  v.location = grid.location;
  v.scalar = pickScalar(fields, grid, v.field);
  int64_t nonfinite = 0;
  for (double& s : v.scalar)
    if (!std::isfinite(s)) {
      ++nonfinite;
      if (grid.nonfinite == "zero") s = 0.0;
    }
  if (nonfinite > 0) {
    if (grid.nonfinite != "zero")
      throw InputError(file, "field '" + v.field + "'",
                       std::to_string(nonfinite) + " of " + std::to_string(v.scalar.size()) +
                           " values are NaN or Inf (set \"nonfinite\": \"zero\" to replace them by 0)");
    diag.notes.push_back("replaced " + std::to_string(nonfinite) + " non-finite values of '" + v.field +
                         "' by 0");
  }
}

void checkCellLimit(int64_t cells, const GridSpec& grid, const Spec& spec, const char* what) {
  if (grid.symmetry.size() > 32 || (cells << grid.symmetry.size()) > spec.limits.max_cells)
    throw InputError(grid.path.string(), "", std::to_string(cells) + " " + what + " x 2^" +
                                                 std::to_string(grid.symmetry.size()) +
                                                 " mirror copies exceed limits.max_cells = " +
                                                 std::to_string(spec.limits.max_cells));
}

Volume tetVolume(TetMesh mesh, const GridSpec& grid, const Spec& spec) {
  const std::string file = grid.path.string();
  if (mesh.tets.empty()) throw InputError(file, "", "no tetrahedra left after splitting and dropping degenerate cells");
  checkCellLimit(int64_t(mesh.tets.size()), grid, spec, "tets");
  applyTransform(mesh, grid.transform, file);
  for (const MirrorSpec& m : grid.symmetry) applyMirror(mesh, m);
  Volume v;
  pickCheckedScalar(v, mesh.fields, grid, mesh.diagnostics);
  v.topology = buildTopology(mesh);
  if (v.topology.nonmanifold_faces > 0)
    mesh.diagnostics.notes.push_back(std::to_string(v.topology.nonmanifold_faces) +
                                     " faces are shared by more than two tets (non-conforming or overlapping "
                                     "cells); left unlinked");
  v.mesh = std::move(mesh);
  return v;
}

// A lattice under trilinear interpolation stays a lattice: the transform
// (affine, so that lines stay lines and the interpolant stays trilinear in
// lattice coordinates) and the mirrors only place it. Each mirror image is a
// volume of its own.
void appendLatticeVolumes(RegularGrid lattice, const GridSpec& grid, const Spec& spec, std::vector<Volume>& out) {
  const std::string file = grid.path.string();
  checkCellLimit(lattice.cellCount(), grid, spec, "cells");
  glm::dmat4 placed(glm::dvec4(lattice.axes[0], 0.0), glm::dvec4(lattice.axes[1], 0.0),
                    glm::dvec4(lattice.axes[2], 0.0), glm::dvec4(lattice.origin, 1.0));
  placed = grid.transform * placed;  // affine: parseSpec refuses any other
  const double det = glm::determinant(glm::dmat3(placed));
  if (!std::isfinite(det) || det == 0.0) throw InputError(file, "transform", "the transform is singular");

  Volume v;
  pickCheckedScalar(v, lattice.fields, grid, lattice.diagnostics);
  lattice.fields.clear();
  v.lattice = std::move(lattice);
  v.worldFromLattice = placed;
  std::vector<Volume> images{std::move(v)};
  for (const MirrorSpec& m : grid.symmetry) {
    glm::dmat4 reflect(1.0);
    reflect[m.axis][m.axis] = -1.0;
    reflect[3][m.axis] = 2.0 * m.offset;
    const size_t n = images.size();
    for (size_t i = 0; i < n; ++i) {
      Volume copy = images[i];
      copy.worldFromLattice = reflect * copy.worldFromLattice;
      images.push_back(std::move(copy));
    }
  }
  for (Volume& image : images) out.push_back(std::move(image));
}

}  // namespace

std::vector<Volume> loadVolumes(const Spec& spec) {
  std::vector<Volume> volumes;
  for (size_t n = 0; n < spec.dataset.grids.size(); ++n) {
    const GridSpec& grid = spec.dataset.grids[n];
    const std::string field = grid.derived ? *grid.derived : grid.field;
    if (grid.reader_options.count("gamma") && !dependsOnGamma(field))
      throw InputError(grid.path.string(), "reader option 'gamma'",
                       "has no effect on field '" + field +
                           "' (gamma enters pressure, temperature, mach, enthalpy and entropy only); remove it");
    GridData data = readGrid(grid);
    if (grid.interpolation == "trilinear") {
      RegularGrid* lattice = std::get_if<RegularGrid>(&data);
      if (!lattice)
        throw InputError(spec.source.string(), "/dataset/grids/" + std::to_string(n) + "/interpolation",
                         "trilinear interpolation needs a regular or rectilinear grid, and " + grid.path.string() +
                             " holds cells of an unstructured or curvilinear mesh; use \"linear\"");
      appendLatticeVolumes(std::move(*lattice), grid, spec, volumes);
    } else {
      volumes.push_back(tetVolume(toTetMesh(std::move(data)), grid, spec));
    }
  }
  return volumes;
}

}  // namespace vkvr
