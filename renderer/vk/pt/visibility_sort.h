// Visibility orders for back-to-front compositing of tetrahedra.
//   mpvonc: Williams 1992, "Visibility ordering meshed polyhedra". Every
//     interior face gives "the cell behind it first"; a topological sort of
//     that DAG is exact for acyclic convex meshes. The non-convex extension
//     (MPVONC) decides among cells that are ready at once by the depth of
//     their centroids, farthest first, which orders cells that no face
//     relates (across gaps and concavities). A cycle in the DAG stalls the
//     sort; it is reported and broken at the farthest remaining cell.
//   centroid: cells by centroid depth, farthest first (approximate, as VTK's
//     vtkCellCenterDepthSort), with a parallel LSD radix sort on the keys.
//   none: mesh order.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tet_mesh.h"
#include "vk/pt/approximations.h"

namespace vkvr::pt {

struct Viewpoint {
  glm::dvec3 eye{0.0};
  glm::dvec3 toEye{0, 0, 1};  // w: unit vector from the scene toward the eye
  bool perspective = false;   // orthographic: the eye is at infinity along toEye
};

struct SortResult {
  std::vector<uint32_t> order;  // back to front
  int64_t cyclesBroken = 0;     // mpvonc: how often a cycle stalled the sort
};

// Depth keys along -w of each tet's centroid (larger = farther).
std::vector<float> centroidDepths(const std::vector<glm::dvec3>& points,
                                  const std::vector<std::array<int32_t, 4>>& tets, const Viewpoint& view);

SortResult visibilityOrder(VisibilitySort sort, const std::vector<glm::dvec3>& points,
                           const std::vector<std::array<int32_t, 4>>& tets, const TetTopology& topology,
                           const Viewpoint& view);

// Indices 0..n-1 ordered by descending key (stable), by a parallel LSD radix
// sort of the keys' order-preserving bit patterns.
std::vector<uint32_t> radixSortDescending(const std::vector<float>& keys);

}  // namespace vkvr::pt
