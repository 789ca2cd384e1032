#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"

namespace vkvr {
namespace {

using test::meshVolume;

// tests/data/mesh/mixed.vtk: 12 points, 12 tets, volume 7/4, 20 boundary
// triangles; vertex field s, vector field v, cell field material.
Spec mixedSpec(const std::string& field = "s") {
  GridSpec g;
  g.path = test::testData("mesh/mixed.vtk");
  g.format = "vtk";
  g.field = field;
  Spec spec;
  spec.dataset.grids = {g};
  return spec;
}

Volume loadOne(const Spec& spec) {
  auto v = loadVolumes(spec);
  EXPECT_EQ(v.size(), 1u);
  return std::move(v.at(0));
}

TEST(LoadVolumes, ReadsPicksTheFieldAndBuildsTopology) {
  const Volume v = loadOne(mixedSpec());
  EXPECT_EQ(v.field, "s");
  EXPECT_EQ(v.location, FieldLocation::Vertex);
  EXPECT_EQ(v.scalar, (std::vector<double>{0, 1, 3, 2, 3, 4, 6, 5, 5.5, 2, 4, 4}));
  EXPECT_EQ(v.topology.boundary.size(), 20u);
  EXPECT_NEAR(meshVolume(v.mesh), 1.75, 1e-12);
}

TEST(LoadVolumes, TransformScalesVolumeByItsDeterminant) {
  Spec spec = mixedSpec();
  glm::dmat4 m(1.0);
  m[0][0] = 2;
  m[1][1] = 3;
  m[2][2] = 0.5;
  m[3] = glm::dvec4(10, -1, 4, 1);  // translation (column-major)
  spec.dataset.grids[0].transform = m;
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.mesh.points[6], glm::dvec3(12, 2, 4.5));
  EXPECT_NEAR(meshVolume(v.mesh), 1.75 * 3.0, 1e-12);
  EXPECT_GT(test::minTetVolume(v.mesh), 0);
}

TEST(LoadVolumes, ReflectingTransformReorientsEveryTet) {
  Spec spec = mixedSpec();
  glm::dmat4 m(1.0);
  m[1][1] = -1;  // y -> -y
  spec.dataset.grids[0].transform = m;
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.mesh.points[2], glm::dvec3(1, -1, 0));
  EXPECT_GT(test::minTetVolume(v.mesh), 0);
  EXPECT_NEAR(meshVolume(v.mesh), 1.75, 1e-12);
  EXPECT_EQ(v.topology.boundary.size(), 20u);
}

TEST(LoadVolumes, SingularTransformIsRefused) {
  Spec spec = mixedSpec();
  glm::dmat4 m(1.0);
  m[2][2] = 0;
  spec.dataset.grids[0].transform = m;
  test::expectInputError([&] { loadVolumes(spec); }, "mixed.vtk", {"singular"});
}

TEST(LoadVolumes, MirrorThroughAFaceOfTheMeshSharesThePlanePoints) {
  Spec spec = mixedSpec();
  spec.dataset.grids[0].symmetry = {{0, 0.0}};  // the plane x = 0 holds the hex's left face
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.mesh.points.size(), 12u + 8u);  // 4 points lie on the plane
  EXPECT_EQ(v.mesh.tets.size(), 24u);
  EXPECT_NEAR(meshVolume(v.mesh), 3.5, 1e-12);
  EXPECT_GT(test::minTetVolume(v.mesh), 0);
  EXPECT_EQ(v.topology.boundary.size(), 2u * (20u - 2u));  // the left face became interior
  EXPECT_EQ(v.topology.nonmanifold_faces, 0);
  ASSERT_EQ(v.scalar.size(), 20u);
  EXPECT_EQ(v.scalar[12], 1.0);  // the image of point 1 (1,0,0), the first point off the plane
  EXPECT_EQ(v.mesh.points[12], glm::dvec3(-1, 0, 0));
}

TEST(LoadVolumes, MirrorsComposeAfterTheTransform) {
  Spec spec = mixedSpec();
  glm::dmat4 m(1.0);
  m[3] = glm::dvec4(0, 0, 5, 1);
  spec.dataset.grids[0].transform = m;
  spec.dataset.grids[0].symmetry = {{2, 0.0}, {1, 3.0}};  // planes in world space
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.mesh.points.size(), 48u);  // no point on either plane
  EXPECT_EQ(v.mesh.tets.size(), 48u);
  EXPECT_NEAR(meshVolume(v.mesh), 4 * 1.75, 1e-12);
  EXPECT_EQ(v.topology.boundary.size(), 80u);
  EXPECT_EQ(v.mesh.points[36], glm::dvec3(0, 6, -5));  // point 0 reflected in z = 0, then y = 3
}

TEST(LoadVolumes, MissingFieldListsTheAvailableOnes) {
  test::expectInputError([] { loadVolumes(mixedSpec("pressure")); }, "mixed.vtk",
                         {"'pressure'", "not in the file", "s (vertex)", "v (vertex, 3 components", "material (cell)",
                          "index (vertex)"});
}

TEST(LoadVolumes, VectorFieldsNeedAComponent) {
  test::expectInputError([] { loadVolumes(mixedSpec("v")); }, "mixed.vtk", {"3 components", "v[0]"});
  const Volume z = loadOne(mixedSpec("v[2]"));
  EXPECT_EQ(z.scalar[8], 1.5);  // z of the pyramid apex
  test::expectInputError([] { loadVolumes(mixedSpec("v[3]")); }, "mixed.vtk", {"out of range"});
  test::expectInputError([] { loadVolumes(mixedSpec("v[x]")); }, "mixed.vtk", {"name[component]"});
}

TEST(LoadVolumes, LocationMustMatchTheField) {
  Spec spec = mixedSpec("s");
  spec.dataset.grids[0].location = FieldLocation::Cell;
  test::expectInputError([&] { loadVolumes(spec); }, "mixed.vtk", {"vertex data", "\"cell\""});
  spec.dataset.grids[0].field = "material";
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.location, FieldLocation::Cell);
  EXPECT_EQ(v.scalar.size(), v.mesh.tets.size());
}

TEST(LoadVolumes, DerivedNameSelectsTheField) {
  Spec spec = mixedSpec("index");
  spec.dataset.grids[0].derived = "index";
  EXPECT_EQ(loadOne(spec).scalar[11], 11.0);
}

TEST(LoadVolumes, NonFiniteScalarsAreRefusedOrZeroedWithTheirCount) {
  std::string t = test::readText(test::testData("mesh/mixed.vtk"));
  const std::string s = "0 1 3 2 3 4 6 5 5.5 2 4 4";
  t.replace(t.find(s), s.size(), "0 1 nan 2 3 4 6 inf 5.5 2 4 4");
  Spec spec = mixedSpec();
  spec.dataset.grids[0].path = test::writeTemp("nan_scalars.vtk", t);
  test::expectInputError([&] { loadVolumes(spec); }, "nan_scalars.vtk", {"2 of 12 values are NaN or Inf"});
  spec.dataset.grids[0].nonfinite = "zero";
  const Volume v = loadOne(spec);
  EXPECT_EQ(v.scalar[2], 0.0);
  EXPECT_EQ(v.scalar[7], 0.0);
  EXPECT_EQ(v.scalar[8], 5.5);
  ASSERT_FALSE(v.mesh.diagnostics.notes.empty());
  EXPECT_NE(v.mesh.diagnostics.notes.back().find("replaced 2 non-finite"), std::string::npos);
}

TEST(LoadVolumes, CellLimitIsCheckedWithMirrorsCounted) {
  Spec spec = mixedSpec();
  spec.limits.max_cells = 12;
  EXPECT_NO_THROW(loadVolumes(spec));
  spec.dataset.grids[0].symmetry = {{0, 0.0}};
  test::expectInputError([&] { loadVolumes(spec); }, "mixed.vtk", {"max_cells = 12"});
}

// gamma enters only the derived quantities built from the pressure; for any
// other field the option would change nothing, so it is refused.
TEST(LoadVolumes, GammaForAFieldThatDoesNotDependOnItIsRefused) {
  GridSpec g;
  g.path = test::testData("plot3d/single_be_f64.xyz");
  g.solution_path = test::testData("plot3d/single_be_f64.q");
  g.format = "plot3d";
  g.reader_options = {{"gamma", "1.3"}};
  Spec spec;
  for (const char* field : {"density", "velocity_magnitude", "kinetic_energy"}) {
    g.field = field;
    spec.dataset.grids = {g};
    test::expectInputError([&] { loadVolumes(spec); }, "single_be_f64.xyz",
                           {"reader option 'gamma'", "has no effect on field '" + std::string(field) + "'"});
  }
  // Where it matters it is read: the pressure p = (gamma - 1)(E - rho |v|^2 / 2) scales with gamma - 1.
  g.field = "pressure";
  spec.dataset.grids = {g};
  const Volume at13 = loadOne(spec);
  spec.dataset.grids[0].reader_options = {{"gamma", "1.5"}};
  const Volume at15 = loadOne(spec);
  ASSERT_EQ(at13.scalar.size(), at15.scalar.size());
  for (size_t i = 0; i < at13.scalar.size(); ++i)
    EXPECT_NEAR(at15.scalar[i], at13.scalar[i] * 0.5 / 0.3, 1e-9 * (1 + std::abs(at15.scalar[i])));
}

TEST(LoadVolumes, UnknownFormatIsAnInputError) {
  Spec spec = mixedSpec();
  spec.dataset.grids[0].format = "stl";
  test::expectInputError([&] { loadVolumes(spec); }, "mixed.vtk", {"unknown mesh format 'stl'"});
}

// tests/data/mesh/image.vtk: 3 x 3 x 2 samples from (1, 2, 3), spacing
// (0.5, 1, 2), density = the sample index (255 for the last).
Spec imageSpec(const std::string& interpolation) {
  GridSpec g;
  g.path = test::testData("mesh/image.vtk");
  g.format = "vtk";
  g.field = "density";
  g.interpolation = interpolation;
  Spec spec;
  spec.source = "image_spec.json";
  spec.dataset.grids = {g};
  return spec;
}

TEST(LoadVolumes, TrilinearKeepsTheLatticeAndPlacesIt) {
  Spec spec = imageSpec("trilinear");
  glm::dmat4 m(1.0);
  m[0][0] = 2;
  m[3] = glm::dvec4(0, 0, 10, 1);
  spec.dataset.grids[0].transform = m;
  const Volume v = loadOne(spec);
  ASSERT_TRUE(v.trilinear());
  EXPECT_TRUE(v.mesh.tets.empty());
  EXPECT_EQ(v.cellCount(), 4);
  EXPECT_TRUE(v.lattice->fields.empty());
  ASSERT_EQ(v.scalar.size(), 18u);
  EXPECT_EQ(v.scalar[17], 255.0);
  // Sample (2, 2, 1) at lattice (1, 2, 2): file space (2, 4, 5), then x doubled and z + 10.
  const glm::dvec4 w = v.worldFromLattice * glm::dvec4(v.lattice->latticePoint(2, 2, 1), 1.0);
  EXPECT_EQ(glm::dvec3(w), glm::dvec3(4, 4, 15));
  // The same data under linear interpolation: the tet split of the same box.
  const Volume t = loadOne(imageSpec("linear"));
  EXPECT_FALSE(t.trilinear());
  EXPECT_EQ(t.mesh.tets.size(), 24u);
  EXPECT_EQ(t.scalar.size(), 18u);
}

TEST(LoadVolumes, TrilinearMirrorImagesAreVolumesOfTheirOwn) {
  Spec spec = imageSpec("trilinear");
  spec.dataset.grids[0].symmetry = {{0, 0.0}, {2, 1.0}};
  const auto v = loadVolumes(spec);
  ASSERT_EQ(v.size(), 4u);
  const glm::dvec3 p = v[0].lattice->latticePoint(0, 0, 0);  // file space (1, 2, 3)
  EXPECT_EQ(glm::dvec3(v[1].worldFromLattice * glm::dvec4(p, 1)), glm::dvec3(-1, 2, 3));
  EXPECT_EQ(glm::dvec3(v[2].worldFromLattice * glm::dvec4(p, 1)), glm::dvec3(1, 2, -1));
  EXPECT_EQ(glm::dvec3(v[3].worldFromLattice * glm::dvec4(p, 1)), glm::dvec3(-1, 2, -1));
  EXPECT_LT(glm::determinant(glm::dmat3(v[1].worldFromLattice)), 0.0);
  spec.limits.max_cells = 15;  // 4 cells x 4 images
  test::expectInputError([&] { loadVolumes(spec); }, "image.vtk", {"4 cells x 2^2", "max_cells = 15"});
}

TEST(LoadVolumes, TrilinearRefusesMeshesNamingTheKey) {
  Spec spec = mixedSpec();
  spec.source = "mixed_spec.json";
  spec.dataset.grids[0].interpolation = "trilinear";
  test::expectInputError([&] { loadVolumes(spec); }, "mixed_spec.json",
                         {"/dataset/grids/0/interpolation", "regular or rectilinear", "mixed.vtk", "\"linear\""});
}

TEST(LoadVolumes, EveryReaderIsReachedThroughTheFormat) {
  GridSpec g;
  g.path = test::testData("mesh/mixed.inp");
  g.format = "ucd";
  EXPECT_EQ(readMesh(g).tets.size(), 12u);
  g.path = test::testData("mesh/two_tets.off");
  g.format = "off";
  EXPECT_EQ(readMesh(g).tets.size(), 2u);
}

}  // namespace
}  // namespace vkvr
