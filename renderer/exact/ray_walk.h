// Where a ray runs through a tetrahedral volume: every (tet, entry, exit)
// segment along the whole line, in depth order per walk. No per-pixel loop
// over cells: the ray enters through boundary faces found in a screen-space
// grid of projected boundary triangles, walks by face adjacency, and
// re-enters at every further boundary entry (non-convex meshes, holes,
// duplicated vertices, overlapping blocks).
//
// Robustness: every decision is taken from the sign of the ray against a
// mesh edge, dot(d, (p - o) x (q - o)) with the edge oriented from its lower
// to its higher vertex index, so a shared edge or face is judged bitwise
// identically from every cell and every boundary triangle: the walk and the
// entry tests are watertight (a ray through an edge or a vertex is never
// lost, and a tet is never entered twice: ties go to the lowest face index,
// and a ray's visited tets are stamped).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"
#include "exact/screen_bins.h"
#include "mesh/tet_mesh.h"

namespace vkvr {

struct TetSegment {
  double tFront = 0.0, tBack = 0.0;  // ray parameters, tFront <= tBack
  double sFront = 0.0, sBack = 0.0;  // the scalar there (equal for cell data)
  int32_t tet = -1;                  // the tet crossed
};

class RayWalker {
 public:
  // Bins the volume's boundary faces (and faces shared by more than two tets,
  // which topology leaves unlinked) by their projection through camera.
  RayWalker(const Volume& volume, const Camera& camera);

  // Per-thread working memory.
  struct Scratch {
    std::vector<uint32_t> stamp;  // per tet: the last ray that visited it
    uint32_t ray = 0;
    struct Hit {
      double t, s;
      int32_t tet;
      int8_t face;
    };
    std::vector<Hit> hits;
  };

  struct Counters {
    int64_t walks = 0, steps = 0;
    int64_t degenerateSteps = 0;  // no face passed the exit test (ray in a face plane); took the nearest
  };

  // Appends the segments of the ray's line (all t, not clipped) through the
  // volume; (px, py) is the ray's continuous image position, which selects
  // the grid cell.
  void segments(const Ray& ray, double px, double py, Scratch& scratch, std::vector<TetSegment>& out,
                Counters& counters) const;

  size_t boundaryFaceCount() const { return faces_.size(); }

 private:
  struct Face {
    int32_t tet;
    int8_t face;
    int8_t exitSign;  // +1 if the sorted vertex order is the outward winding, else -1
    int32_t v[3];     // vertex ids, ascending
  };
  void walk(const Ray& ray, const Scratch::Hit& entry, Scratch& scratch, std::vector<TetSegment>& out,
            Counters& counters) const;

  // The world corners of the faces a ray may enter through, in faces_' order.
  static std::vector<std::array<glm::dvec3, 3>> faceCorners(const Volume& volume);

  const Volume& volume_;
  std::vector<Face> faces_;
  ScreenBins bins_;  // faces_ by their projections
};

}  // namespace vkvr
