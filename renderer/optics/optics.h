// The optical model's segment integral (Williams & Max 1992; the Psi form of
// Moreland & Angel 2004). This is the one C++ statement of the optical math;
// shaders/optics.glsl is its GLSL twin, and tests/vk proves they agree.
//
// Along a piece of ray of length L, from its back end (away from the eye) to
// its front end (toward the eye), extinction tau and colour c vary linearly
// in distance. Light I_in entering the back leaves the front as
//     I_out = emitted + transmittance * I_in.
// williams_max: g = kappa * tau (colour gives kappa); wilhelms_van_gelder:
// g = c. emission_only: tau = 0 for attenuation; absorption_only: g = 0.
#pragma once

#include <glm/glm.hpp>

#include "spec/spec.h"

namespace vkvr {

struct RayPiece {
  double length = 0.0;
  double tauFront = 0.0, tauBack = 0.0;     // extinction at the front (eye side) and back ends
  glm::dvec3 colorFront{0.0}, colorBack{0.0};
};

struct PieceLight {
  glm::dvec3 emitted{0.0};    // light leaving the front end when nothing enters the back
  double transmittance = 1.0; // exp(-integral of tau)
};

PieceLight integratePiece(const RayPiece& piece, OpticalModel model, Glow glow);

// Moreland & Angel's Psi = (1/D) * integral_0^D exp(-integral_s^D tau) ds for
// tau linear from tauBack*D (=: a) at s = 0 to tauFront*D (=: b) at s = D,
// written as a function of the optical depths a = tauBack*D, b = tauFront*D.
double psi(double tauBackD, double tauFrontD);

// Beyond a single material: where grids overlap, extinction adds and so does
// glow, and with williams_max the summed glow sum_i kappa_i tau_i is quadratic
// along the piece. A glow quadratic in x in [0, 1] (x = 0 at the front) is
// given by its Bernstein coefficients: g(x) = g0 (1-x)^2 + g1 2x(1-x) + g2 x^2.
// Non-negative coefficients make every sum below cancellation-free.
struct GlowPiece {
  double length = 0.0;
  double tauFront = 0.0, tauBack = 0.0;
  glm::dvec3 glowBernstein[3] = {glm::dvec3(0.0), glm::dvec3(0.0), glm::dvec3(0.0)};
};

// The same integral as integratePiece for a GlowPiece; model selects what
// attenuates (emission_only: nothing; absorption_only: no glow).
PieceLight integrateGlowPiece(const GlowPiece& piece, OpticalModel model);

// The glow of one material on a piece, as a GlowPiece (williams_max: the
// product kappa * tau; wilhelms_van_gelder: the colour itself).
GlowPiece glowPieceOf(const RayPiece& piece, Glow glow);

// Bernstein moments of the transmittance to the front end, in optical depths
// a = tauFront*L, b = tauBack*L: with O(x) = a x + (b - a) x^2 / 2,
//   B0 = int_0^1 (1-x)^2 e^{-O}, B1 = int_0^1 2x(1-x) e^{-O}, B2 = int_0^1 x^2 e^{-O},
// and transmittance = e^{-O(1)} = e^{-(a+b)/2}. B0 + B1 + B2 = psi.
struct TransmittanceMoments {
  double bernstein[3] = {0.0, 0.0, 0.0};
  double transmittance = 1.0;
};
TransmittanceMoments transmittanceMoments(double tauFrontD, double tauBackD);

}  // namespace vkvr
