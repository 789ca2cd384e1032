// Derived PLOT3D quantities against hand-computed closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/derived_fields.h"
#include "util/error.h"

namespace vkvr {
namespace {

// rho = 2, v = (3, 0, 4) (|v| = 5), p = 1.5, gamma = 1.4:
// E = p/(gamma-1) + rho |v|^2 / 2 = 3.75 + 25 = 28.75.
TEST(DerivedFields, HandComputedState) {
  const FlowQuantities f = deriveFlowQuantities({2.0, {6.0, 0.0, 8.0}, 28.75}, 1.4);
  EXPECT_DOUBLE_EQ(f.velocity.x, 3.0);
  EXPECT_DOUBLE_EQ(f.velocity.z, 4.0);
  EXPECT_DOUBLE_EQ(f.velocity_magnitude, 5.0);
  EXPECT_NEAR(f.pressure, 1.5, 1e-14);
  EXPECT_NEAR(f.temperature, 0.75, 1e-14);
  EXPECT_NEAR(f.mach, 5.0 / std::sqrt(1.05), 1e-14);        // c^2 = 1.4 * 1.5 / 2
  EXPECT_NEAR(f.enthalpy, 3.5 * 0.75, 1e-13);               // gamma/(gamma-1) p/rho
  EXPECT_NEAR(f.entropy, std::log(2.1 / std::pow(2.0, 1.4)) / 0.4, 1e-13);
  EXPECT_DOUBLE_EQ(f.kinetic_energy, 12.5);
}

// The nondimensional freestream: rho = 1, p = 1/gamma, |v| = M.
TEST(DerivedFields, FreestreamHasUnitSoundSpeedAndZeroEntropy) {
  for (double gamma : {1.4, 1.67}) {
    const double mach = 2.95;
    const double e = (1.0 / gamma) / (gamma - 1.0) + 0.5 * mach * mach;
    const FlowQuantities f = deriveFlowQuantities({1.0, {mach, 0.0, 0.0}, e}, gamma);
    EXPECT_NEAR(f.pressure, 1.0 / gamma, 1e-14);
    EXPECT_NEAR(f.temperature, 1.0 / gamma, 1e-14);
    EXPECT_NEAR(f.mach, mach, 1e-13);
    EXPECT_NEAR(f.entropy, 0.0, 1e-13);
  }
}

TEST(DerivedFields, NonPositivePressureMakesMachAndEntropyUndefined) {
  const FlowQuantities f = deriveFlowQuantities({1.0, {1.0, 0.0, 0.0}, 0.0}, 1.4);
  EXPECT_NEAR(f.pressure, -0.2, 1e-15);
  EXPECT_TRUE(std::isnan(f.mach));
  EXPECT_TRUE(std::isnan(f.entropy));
}

TEST(DerivedFields, ZeroDensityFollowsVtkConvention) {
  const FlowQuantities f = deriveFlowQuantities({0.0, {1.0, 2.0, 2.0}, 10.0}, 1.4);
  EXPECT_DOUBLE_EQ(f.velocity_magnitude, 3.0);  // divided by 1
}

TEST(DerivedFields, VectorMagnitudeOfAnyThreeComponentField) {
  const MeshField v{"w", FieldLocation::Cell, 3, {3, 4, 12, 0, 0, -2}};
  const MeshField m = vectorMagnitude(v, "w_mag");
  EXPECT_EQ(m.name, "w_mag");
  EXPECT_EQ(m.location, FieldLocation::Cell);
  ASSERT_EQ(m.values.size(), 2u);
  EXPECT_DOUBLE_EQ(m.values[0], 13.0);
  EXPECT_DOUBLE_EQ(m.values[1], 2.0);
  EXPECT_THROW(vectorMagnitude(MeshField{"s", FieldLocation::Vertex, 1, {1, 2}}, "x"), InputError);
}

TEST(DerivedFields, AddDerivedFieldsFillsEveryNamedField) {
  TetMesh mesh;
  mesh.points = {{0, 0, 0}, {1, 0, 0}};
  mesh.fields.push_back({"density", FieldLocation::Vertex, 1, {2.0, 1.0}});
  mesh.fields.push_back({"momentum", FieldLocation::Vertex, 3, {6.0, 0.0, 8.0, 1.0, 0.0, 0.0}});
  mesh.fields.push_back({"energy", FieldLocation::Vertex, 1, {28.75, 0.0}});
  addDerivedFields(mesh, 1.4);
  for (const std::string& name : derivedFieldNames()) {
    const MeshField* f = mesh.findField(name);
    ASSERT_NE(f, nullptr) << name;
    EXPECT_EQ(f->values.size(), 2u * size_t(f->components)) << name;
  }
  EXPECT_NEAR(mesh.findField("pressure")->values[0], 1.5, 1e-14);
  EXPECT_NEAR(mesh.findField("pressure")->values[1], -0.2, 1e-15);
  EXPECT_EQ(mesh.findField("velocity")->components, 3);
  // The undefined point is reported.
  ASSERT_FALSE(mesh.diagnostics.notes.empty());
  EXPECT_NE(mesh.diagnostics.notes.back().find("at 1 points"), std::string::npos);
  // Recomputing replaces rather than duplicates.
  const size_t count = mesh.fields.size();
  addDerivedFields(mesh, 1.4);
  EXPECT_EQ(mesh.fields.size(), count);
}

TEST(DerivedFields, MissingOrMalformedInputsAreInputErrors) {
  TetMesh mesh;
  mesh.points = {{0, 0, 0}};
  mesh.fields.push_back({"density", FieldLocation::Vertex, 1, {1.0}});
  mesh.fields.push_back({"momentum", FieldLocation::Vertex, 1, {1.0}});
  mesh.fields.push_back({"energy", FieldLocation::Vertex, 1, {1.0}});
  EXPECT_THROW(addDerivedFields(mesh, 1.4), InputError);  // momentum has 1 component
  mesh.fields.erase(mesh.fields.begin() + 1);
  EXPECT_THROW(addDerivedFields(mesh, 1.4), InputError);  // no momentum
  EXPECT_THROW(addDerivedFields(mesh, 1.0), InputError);  // gamma must exceed 1
}

}  // namespace
}  // namespace vkvr
