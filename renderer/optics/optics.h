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

}  // namespace vkvr
