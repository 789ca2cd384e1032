// The one tetrahedral mesh type every reader produces and every renderer
// consumes. Hexahedra, wedges and pyramids are split into tetrahedra by the
// readers (conformingly: a shared face is split the same way on both sides).
//
// Contract for the rest of vkvr: fields may be added, never renamed.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "spec/spec.h"

namespace vkvr {

struct MeshField {
  std::string name;
  FieldLocation location = FieldLocation::Vertex;
  int components = 1;
  std::vector<double> values;  // size = components * (points or tets)
};

// What a reader found and did, for `vkvr info` and for honest reporting.
struct MeshDiagnostics {
  std::map<std::string, int64_t> source_cells;  // cell type name -> count as read
  int64_t degenerate_cells = 0;  // cells with zero-volume tets (relative to the cell's size); those dropped
  int64_t inverted_cells = 0;    // negative orientation; reoriented
  int64_t blanked_points = 0;    // PLOT3D iblank == 0 points
  int64_t dropped_cells = 0;     // cells not kept (blanked, degenerate)
  // Tets (after splitting) dropped for zero volume. A source cell losing some
  // but not all of its tets counts in degenerate_cells; losing all, in
  // dropped_cells too.
  int64_t degenerate_tets = 0;
  int64_t skipped_cells = 0;     // non-volume cells (triangles, lines, ...) ignored
  std::vector<std::string> notes;
};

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
// with its scalar chosen. Several grids of a spec become several Volumes.
struct Volume {
  TetMesh mesh;                  // points in world space (after transform)
  FieldLocation location = FieldLocation::Vertex;
  std::vector<double> scalar;    // per vertex or per tet, by location
  std::string field;             // the field it came from (name[component] for vectors)
  TetTopology topology;
};

// Loads every grid of spec.dataset. Throws InputError for unreadable data,
// a missing field, NaN/Inf scalars (with their count), etc.
std::vector<Volume> loadVolumes(const Spec& spec);

}  // namespace vkvr
