// Derived fields: the paper's "mathematical operations on the field values"
// (Williams & Uselton 1996, Section 3), computed per vertex from the PLOT3D
// conserved variables q = (rho, rho*u, rho*v, rho*w, E).
//
// Units are PLOT3D's nondimensional ones: density scaled by rho_inf, velocity
// by the freestream speed of sound c_inf, energy and pressure by
// rho_inf c_inf^2, gas constant R = 1 (as VTK's reader, R = 1 by default).
// The freestream then has p_inf = 1/gamma and T_inf = 1/gamma.
// PLOT3D function numbers are those of VTK's vtkMultiBlockPLOT3DReader.
//
// Where density is 0 (e.g. unused or blanked points) velocity is undefined;
// like VTK we divide by 1 instead, so that such points carry finite values,
// and count them in the mesh's diagnostics notes. Mach number and entropy
// are NaN where pressure (or density) is not positive: they are undefined
// there (the combustor q file stores energy = 0, so its pressure is < 0).
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tet_mesh.h"

namespace vkvr {

inline constexpr double kDefaultGamma = 1.4;  // ratio of specific heats (air)

// One point's conserved variables (PLOT3D q).
struct ConservedState {
  double density = 1.0;         // rho                  (function 100)
  glm::dvec3 momentum{0.0};     // rho * v              (function 202)
  double energy = 0.0;          // E, stagnation energy per volume (function 163)
};

// The derived quantities at one point.
struct FlowQuantities {
  glm::dvec3 velocity{0.0};   // v = m / rho                                (function 200)
  double velocity_magnitude;  // |v|                                        (function 153)
  double pressure;            // p = (gamma-1) (E - rho |v|^2 / 2)          (function 110)
  double temperature;         // T = p / (rho R), R = 1                     (function 120)
  double mach;                // M = |v| / sqrt(gamma p / rho)              (function 112)
  double enthalpy;            // h = gamma (E/rho - |v|^2/2) = gamma/(gamma-1) p/rho (function 130)
  double entropy;             // s = R/(gamma-1) ln((p/p_inf) / (rho/rho_inf)^gamma),
                              //     p_inf = 1/gamma, rho_inf = 1          (function 170)
  double kinetic_energy;      // |v|^2 / 2, per unit mass as VTK           (function 144)
};

FlowQuantities deriveFlowQuantities(const ConservedState& q, double gamma = kDefaultGamma);

// Names of the fields addDerivedFields adds, in order.
const std::vector<std::string>& derivedFieldNames();
// Whether the field's values depend on gamma (the PLOT3D reader option).
bool dependsOnGamma(const std::string& field);

// |vector| per tuple of any 3-component field; same location as the input.
MeshField vectorMagnitude(const MeshField& vector, std::string name);

// Adds the fields of derivedFieldNames() (vertex located; "velocity" has 3
// components) computed from the mesh's "density", "momentum" (3 components)
// and "energy" vertex fields. Throws InputError if they are missing or
// malformed. Replaces existing fields of the same names.
void addDerivedFields(TetMesh& mesh, double gamma = kDefaultGamma);

}  // namespace vkvr
