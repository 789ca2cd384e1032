// The one tetrahedral mesh type every reader produces and every renderer
// consumes. Hexahedra, wedges and pyramids are split into tetrahedra by the
// readers (conformingly: a shared face is split the same way on both sides).
//
// Contract for the rest of vkvr: fields may be added, never renamed.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/mesh_field.h"
#include "mesh/regular_grid.h"
#include "spec/spec.h"

namespace vkvr {

struct TetMesh {
  std::vector<glm::dvec3> points;
  // Vertex indices, positively oriented: dot(cross(b-a, c-a), d-a) > 0.
  std::vector<std::array<int32_t, 4>> tets;
  std::vector<MeshField> fields;
  MeshDiagnostics diagnostics;

  const MeshField* findField(const std::string& name) const;
};

// Face adjacency. Face k of a tet is the face opposite its vertex k.
struct TetTopology {
  // neighbor[t][k]: the tet across face k of tet t, or -1 on the boundary.
  std::vector<std::array<int32_t, 4>> neighbor;
  struct BoundaryFace {
    int32_t tet;
    int8_t face;
  };
  std::vector<BoundaryFace> boundary;
  // Faces shared by more than two tets (a non-conforming or overlapping mesh):
  // how many distinct faces, and every (tet, face) on them. They are left
  // unlinked (neighbor -1) and are not boundary faces.
  int64_t nonmanifold_faces = 0;
  std::vector<BoundaryFace> nonmanifold;
};

TetTopology buildTopology(const TetMesh& mesh);

// Vertex indices of face k of tet t (the three vertices other than k), ordered
// so that the face normal (right-hand rule) points out of the tet.
std::array<int32_t, 3> tetFace(const std::array<int32_t, 4>& tet, int k);

double signedVolume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d);

// A renderable volume: one grid of the spec, loaded, transformed, mirrored,
// with its scalar chosen. Several grids of a spec become several Volumes
// (a trilinear grid with mirror symmetry becomes one per mirror image).
struct Volume {
  // Linear interpolation: the tets, points in world space (after transform
  // and mirrors). Empty for a trilinear volume.
  TetMesh mesh;
  FieldLocation location = FieldLocation::Vertex;
  // Per vertex or per tet (linear); per sample or per cell, i fastest (trilinear).
  std::vector<double> scalar;
  std::string field;             // the field it came from (name[component] for vectors)
  TetTopology topology;
  // Trilinear interpolation: the lattice (its fields dropped: the scalar is
  // above) and its affine placement, world = worldFromLattice * (x, y, z, 1)
  // for lattice coordinates (x, y, z): the file's origin and axes, then the
  // spec's transform, then the mirror.
  std::optional<RegularGrid> lattice;
  glm::dmat4 worldFromLattice{1.0};

  bool trilinear() const { return lattice.has_value(); }
  int64_t cellCount() const { return lattice ? lattice->cellCount() : int64_t(mesh.tets.size()); }
};

// Loads every grid of spec.dataset. Throws InputError for unreadable data,
// a missing field, NaN/Inf scalars (with their count), trilinear
// interpolation asked of a grid that is not a lattice, etc.
std::vector<Volume> loadVolumes(const Spec& spec);

}  // namespace vkvr
