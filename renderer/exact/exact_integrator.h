// The exact CPU integrator: the benchmark image of a generation spec
// (docs/exact.md). Per pixel ray, the segments of every grid, clipped to
// [near, far]: tets by adjacency (RayWalker), split at every transfer-function
// breakpoint so that tau and colour are linear on each piece (integrated in
// closed form, optics.h); trilinear lattice cells by a 3-D DDA
// (LatticeWalker), cut at every root of the cubic scalar at a breakpoint
// (trilinear_cell.h; integrated by cubic_piece.h). Where grids overlap,
// extinction and glow add. The pieces are composited back to front over the
// background:
//   RGB = intensity reaching the eye, A = 1 - total transmittance.
// samples_per_pixel = N > 1 averages an N x N stratified pattern (the centres
// of N x N equal sub-squares of the pixel's unit square around its sample
// point). The result does not depend on the thread count.
#pragma once

#include <cstdint>
#include <vector>

#include "camera/camera.h"
#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr {

struct ExactOptions {
  int threads = 0;        // 0: all hardware threads
  bool progress = false;  // a progress bar on stderr (callers pass isatty(2))
};

struct ExactStats {
  int64_t rays = 0, walks = 0, steps = 0, pieces = 0;
  int64_t degenerateSteps = 0;  // see RayWalker::Counters
  int64_t latticeCells = 0;     // trilinear cells walked through one by one (LatticeWalker)
  int64_t clearCells = 0;       // of those, stepped over: no extinction and no glow on their value range
  int64_t clearBricks = 0;      // bricks of clear cells stepped over at once
  double seconds = 0.0;
};

ImageRGBA renderExact(const Spec& spec, const std::vector<Volume>& volumes, const ExactOptions& options,
                      ExactStats* stats = nullptr);

}  // namespace vkvr
