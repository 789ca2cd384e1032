// The ray marcher's per-pixel offsets of the first sample (jitter=white|blue),
// a fraction of a step in [0, 1), from an N x N tile repeated over the image
// (VTK jitters with a fixed 64 x 64 tile of noise). Blue noise is Ulichney's
// void-and-cluster (1993): ranks whose low frequencies are weak, so the
// marcher's view-aligned error turns into fine-grained noise that the eye and
// the harness's noise filter separate from structure; white noise is
// independent uniform offsets. Deterministic: the same tile every run.
#pragma once

#include <vector>

namespace vkvr::raymarch {

enum class Jitter;

// n x n offsets, row by row (row = pixel row modulo n), each in (0, 1). For
// Jitter::Blue they are (rank + 1/2) / n^2, every rank once.
std::vector<float> jitterPattern(Jitter kind, int n);

}  // namespace vkvr::raymarch
