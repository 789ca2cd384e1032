#include "mesh/derived_fields.h"

#include <cmath>
#include <limits>

#include "util/error.h"

namespace vkvr {

FlowQuantities deriveFlowQuantities(const ConservedState& q, double gamma) {
  // rho = 0 would make every quantity undefined; VTK's convention (divide by 1)
  // keeps unused points finite. The caller counts such points.
  const double rho = q.density != 0.0 ? q.density : 1.0;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  FlowQuantities f;
  f.velocity = q.momentum / rho;
  const double v2 = glm::dot(f.velocity, f.velocity);
  f.velocity_magnitude = std::sqrt(v2);
  f.kinetic_energy = 0.5 * v2;
  f.pressure = (gamma - 1.0) * (q.energy - 0.5 * rho * v2);
  f.temperature = f.pressure / rho;
  f.enthalpy = gamma * (q.energy / rho - 0.5 * v2);
  const bool thermodynamic = f.pressure > 0.0 && rho > 0.0;
  f.mach = thermodynamic ? f.velocity_magnitude / std::sqrt(gamma * f.pressure / rho) : nan;
  const double pInf = 1.0 / gamma;
  f.entropy = thermodynamic ? std::log((f.pressure / pInf) / std::pow(rho, gamma)) / (gamma - 1.0) : nan;
  return f;
}

const std::vector<std::string>& derivedFieldNames() {
  static const std::vector<std::string> names{"velocity",    "velocity_magnitude", "pressure",
                                              "temperature", "mach",               "enthalpy",
                                              "entropy",     "kinetic_energy"};
  return names;
}

bool dependsOnGamma(const std::string& field) {
  for (const char* name : {"pressure", "temperature", "mach", "enthalpy", "entropy"})
    if (field == name) return true;
  return false;
}

MeshField vectorMagnitude(const MeshField& vector, std::string name) {
  if (vector.components != 3 || vector.values.size() % 3 != 0)
    throw InputError("", "field '" + vector.name + "'",
                     "expected a 3-component field for a magnitude, got " + std::to_string(vector.components) +
                         " components");
  MeshField m{std::move(name), vector.location, 1, {}};
  m.values.resize(vector.values.size() / 3);
  for (size_t i = 0; i < m.values.size(); ++i)
    m.values[i] = std::hypot(vector.values[3 * i], vector.values[3 * i + 1], vector.values[3 * i + 2]);
  return m;
}

namespace {
const MeshField& requireVertexField(const TetMesh& mesh, const std::string& name, int components) {
  const MeshField* f = mesh.findField(name);
  if (f == nullptr) throw InputError("", "field '" + name + "'", "needed for derived fields but not in the mesh");
  if (f->location != FieldLocation::Vertex || f->components != components ||
      f->values.size() != mesh.points.size() * size_t(components))
    throw InputError("", "field '" + name + "'",
                     "expected a vertex field of " + std::to_string(components) + " component(s) per point");
  return *f;
}

void setField(TetMesh& mesh, MeshField field) {
  for (MeshField& f : mesh.fields)
    if (f.name == field.name) {
      f = std::move(field);
      return;
    }
  mesh.fields.push_back(std::move(field));
}
}  // namespace

void addDerivedFields(TetMesh& mesh, double gamma) {
  if (!(gamma > 1.0) || !std::isfinite(gamma))
    throw InputError("", "gamma", "ratio of specific heats must be finite and > 1, got " + std::to_string(gamma));
  const size_t n = mesh.points.size();
  const MeshField& rho = requireVertexField(mesh, "density", 1);
  const MeshField& mom = requireVertexField(mesh, "momentum", 3);
  const MeshField& energy = requireVertexField(mesh, "energy", 1);

  const auto& names = derivedFieldNames();
  std::vector<MeshField> out;
  for (const std::string& name : names)
    out.push_back(MeshField{name, FieldLocation::Vertex, name == "velocity" ? 3 : 1, {}});
  for (MeshField& f : out) f.values.resize(n * size_t(f.components));

  int64_t zeroDensity = 0, undefined = 0;
  for (size_t i = 0; i < n; ++i) {
    const ConservedState q{rho.values[i], {mom.values[3 * i], mom.values[3 * i + 1], mom.values[3 * i + 2]},
                           energy.values[i]};
    if (q.density == 0.0) ++zeroDensity;
    const FlowQuantities f = deriveFlowQuantities(q, gamma);
    if (std::isnan(f.mach)) ++undefined;
    for (int c = 0; c < 3; ++c) out[0].values[3 * i + c] = f.velocity[c];
    out[1].values[i] = f.velocity_magnitude;
    out[2].values[i] = f.pressure;
    out[3].values[i] = f.temperature;
    out[4].values[i] = f.mach;
    out[5].values[i] = f.enthalpy;
    out[6].values[i] = f.entropy;
    out[7].values[i] = f.kinetic_energy;
  }
  for (MeshField& f : out) setField(mesh, std::move(f));
  if (zeroDensity > 0)
    mesh.diagnostics.notes.push_back("derived fields: " + std::to_string(zeroDensity) +
                                     " points with density 0 (treated as 1 for velocity, as VTK)");
  if (undefined > 0)
    mesh.diagnostics.notes.push_back("derived fields: mach and entropy undefined (NaN) at " +
                                     std::to_string(undefined) + " points with pressure <= 0");
}

}  // namespace vkvr
