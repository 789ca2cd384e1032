// The optical math of one lattice cell under trilinear interpolation,
// crossed by a ray: the one C++ statement of it, written to be mirrored
// line for line by a shader (a ray marcher stepping cell by cell).
//
// In cell coordinates u in [0, 1]^3 the scalar is the trilinear
//     f(u) = sum_{ijk} f_ijk (i ? u_x : 1 - u_x)(j ? u_y : 1 - u_y)(k ? u_z : 1 - u_z).
// Along the ray's segment from u0 (entry) to u1 (exit), u(x) = u0 + x (u1 - u0)
// with x in [0, 1] from the front, f is affine in each coordinate separately,
// so s(x) = f(u(x)) is a cubic whose Bernstein coefficients are the blossom of
// f: with the box corners c_S (coordinates in S taken from u1, the rest from u0),
//     b0 = f(u0),  b1 = mean_{|S|=1} f(c_S),  b2 = mean_{|S|=2} f(c_S),  b3 = f(u1),
// i.e. the eight values of f at the corners of the box spanned by u0 and u1.
//
// The segment is cut at every root of s(x) = s_b, s_b a transfer-function
// breakpoint, so that on each piece extinction and colour are the table's
// affine functions of s, hence cubics in x (their Bernstein coefficients are
// the table applied to s's, on the piece). Isolation: s' is a quadratic;
// its roots in (0, 1) split the segment into intervals on which s is
// monotone; on each, a breakpoint strictly between the end values has exactly
// one root (found by Newton's method kept inside its bracket), and a
// breakpoint equal to s at a critical point (a tangency, or a double root) is
// a cut there. Roots at the cell walls (x = 0, 1) need no cut. The table
// piece of each piece is the one governing s at its midpoint (so at a
// discontinuity each side has its own). Each piece is then integrated by
// cubic_piece.h and the pieces are composited front to back.
#pragma once

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "optics/bernstein.h"
#include "optics/cubic_piece.h"
#include "transfer/transfer_function.h"

namespace vkvr {

struct TrilinearSegment {
  std::array<double, 8> corner{};  // f at the cell's corners, index i + 2 j + 4 k
  glm::dvec3 entry{0.0}, exit{0.0};  // cell coordinates (in [0, 1]^3) at the front and back ends
  double length = 0.0;               // world length of the segment
};

// s(x) along the segment, Bernstein coefficients (b0 = f(entry), b3 = f(exit)).
bernstein::Poly<double, 4> scalarAlong(const TrilinearSegment& segment);

// The pieces of the segment between consecutive breakpoint roots, front to
// back: x0 < x1 (fractions of the segment) and the piece's tau and colour.
struct CellPiece {
  double x0 = 0.0, x1 = 1.0;
  CubicRayPiece piece;
};
void cellPieces(const TrilinearSegment& segment, const TransferFunction& tf, std::vector<double>& cuts,
                std::vector<CellPiece>& out);

// The light of the whole segment (its pieces integrated and composited front
// to back): what a ray gains and keeps crossing the cell. cuts is scratch.
PieceLight integrateTrilinearSegment(const TrilinearSegment& segment, const TransferFunction& tf,
                                     OpticalModel model, Glow glow, std::vector<double>& cuts);

// The interior roots of s(x) = s_b for every breakpoint s_b, appended to cuts
// ascending (the cut points of cellPieces).
void breakpointCuts(const bernstein::Poly<double, 4>& s, const TransferFunction& tf, std::vector<double>& cuts);

}  // namespace vkvr
