// The exact CPU integrator: the benchmark image of a generation spec
// (docs/exact.md). Per pixel ray, the segments of every grid (RayWalker),
// clipped to [near, far], split at every transfer-function breakpoint so that
// tau and colour are linear on each piece; where grids overlap, extinction
// and glow add. Each piece is integrated in closed form (optics.h) and the
// pieces are composited back to front over the background:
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
  double seconds = 0.0;
};

ImageRGBA renderExact(const Spec& spec, const std::vector<Volume>& volumes, const ExactOptions& options,
                      ExactStats* stats = nullptr);

}  // namespace vkvr
