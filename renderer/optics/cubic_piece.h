// The optical model's integral along a piece of ray on which extinction is a
// cubic in distance and the glow a polynomial of degree at most six: a piece
// of a trilinear cell between transfer-function breakpoints
// (trilinear_cell.h), where the scalar is a cubic and extinction and colour
// are linear in it; under williams_max the glow kappa * tau is their product
// (degree six), under wilhelms_van_gelder the colour itself; where grids
// overlap, extinctions add and so do glows.
//
// With x in [0, 1] from the front (eye) end to the back and L the length,
//     O(x) = L int_0^x tau              (a quartic: the exact antiderivative)
//     transmittance = e^{-O(1)},  emitted = L int_0^1 g(x) e^{-O(x)} dx.
// The emission has no closed form. It is summed by Gauss-Legendre rules on
// parts of the piece of optical depth at most kPartDepth each (so e^{-O}
// falls by at most that factor's exponential within a part), with the number
// of nodes chosen by the part's depth from measured tiers (docs/exact.md):
// every tier's worst relative error, over random and adversarial cubics
// against adaptive quadrature in long double, is below 1e-11; the bound the
// tests assert is 1e-9. Parts whose remaining glow, at most
// e^{-O(start)} L (1 - start) max g_k, is below 1e-14 of what the piece has
// emitted so far are not summed.
//
// The linear pieces of optics.h (tets, cell data) are the special case of
// constant-slope tau; they keep their closed forms there.
#pragma once

#include "optics/bernstein.h"
#include "optics/optics.h"

namespace vkvr {

struct CubicRayPiece {
  double length = 0.0;
  bernstein::Poly<double, 4> tau{};        // extinction, Bernstein coefficients in x (front to back)
  bernstein::Poly<glm::dvec3, 4> color{};  // kappa (williams_max) or the glow (wilhelms_van_gelder)
};

struct CubicGlowPiece {
  double length = 0.0;
  bernstein::Poly<double, 4> tau{};
  bernstein::Poly<glm::dvec3, 7> glow{};  // g(x), degree six
};

// The glow of one material on a cubic piece (williams_max: kappa * tau;
// wilhelms_van_gelder: the colour, raised to degree six).
CubicGlowPiece glowPieceOf(const CubicRayPiece& piece, Glow glow);

// emitted and transmittance of the piece; model selects what attenuates
// (emission_only: nothing; absorption_only: no glow).
PieceLight integrateGlowPiece(const CubicGlowPiece& piece, OpticalModel model);

PieceLight integratePiece(const CubicRayPiece& piece, OpticalModel model, Glow glow);

// The optical depth of a part above which a part is split in two.
inline constexpr double kPartDepth = 1.0;

}  // namespace vkvr
