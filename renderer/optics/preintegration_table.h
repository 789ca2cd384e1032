// Full pre-integration (Roettger, Kraus & Ertl 2000; Engel, Kraus & Ertl 2001):
// the light of a ray segment through a cell, whose scalar runs linearly from
// sFront (eye side) to sBack over length L, tabulated over (sFront, sBack, L)
// so that a renderer looks it up instead of integrating per fragment.
//
// Every entry is the exact segment integral: the scalar interval split at the
// transfer function's breakpoints (TransferFunction::linearPieces, as the
// exact CPU integrator does), each piece integrated by integratePiece
// (optics.h), the pieces composited. Device-independent; method pt uploads it
// (preint:N) and shaders/preint.glsl is the GLSL twin of lookup().
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "optics/optics.h"
#include "spec/spec.h"
#include "transfer/transfer_function.h"

namespace vkvr {

// The exact light of a segment of the given length whose scalar is linear
// from sFront to sBack (any order, any values).
PieceLight segmentLight(const TransferFunction& tf, OpticalModel model, Glow glow, double sFront, double sBack,
                        double length);

// n samples on each of three axes: front scalar and back scalar at
// sMin + i (sMax - sMin) / (n - 1), length at k lengthMax / (n - 1). Lookups
// outside the axes clamp to them, so sMin..sMax must cover the data's scalars
// and lengthMax the longest segment.
struct PreintegrationTable {
  int n = 0;
  double sMin = 0, sMax = 1, lengthMax = 1;
  std::vector<glm::vec4> entries;  // (emitted rgb, transmittance) at index(front, back, length)

  size_t index(int front, int back, int length) const {
    return (size_t(length) * size_t(n) + size_t(back)) * size_t(n) + size_t(front);
  }
  // Trilinear interpolation between the eight surrounding entries.
  glm::dvec4 lookup(double sFront, double sBack, double length) const;
  // The GPU layout read by shaders/preint.glsl: sMin, sMax, lengthMax, n, then
  // the entries as four floats each.
  std::vector<float> packed() const;
};

// n in [2, 128] (128^3 entries are 32 MiB). A degenerate axis (sMax <= sMin,
// lengthMax <= 0) is widened to unit width: every lookup then lands on its
// first node.
PreintegrationTable buildPreintegrationTable(const TransferFunction& tf, OpticalModel model, Glow glow, double sMin,
                                             double sMax, double lengthMax, int n);

}  // namespace vkvr
