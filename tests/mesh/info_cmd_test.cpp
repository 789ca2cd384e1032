// `vkvr info` end to end (the CLI binary of this build).
#include <array>
#include <cstdio>

#include <gtest/gtest.h>
#include <sys/wait.h>

#include "image/image.h"
#include "mesh/mesh_test_util.h"
#include "reliability/reliability_util.h"

namespace vkvr {
namespace {

using test::CliResult;

CliResult vkvr(const std::string& args) { return test::runVkvr(args); }

void expectLines(const std::string& out, std::initializer_list<std::string> lines) {
  for (const auto& l : lines) EXPECT_NE(out.find(l + "\n"), std::string::npos) << "'" << l << "' not in:\n" << out;
}

TEST(InfoCommand, DescribesAMesh) {
  const CliResult r = vkvr("info " + test::testData("mesh/mixed.vtk").string());
  ASSERT_EQ(r.status, 0) << r.out;
  expectLines(r.out, {"format: vtk", "points: 12", "tets: 12",
                      "source cells: hexahedron 1 pyramid 1 tetra 1 triangle 1 wedge 1",
                      "bounds: x [0, 2] y [-0.5, 1] z [0, 1.5]", "volume: 1.75",
                      "  s (vertex, 1 component) [0, 6]", "  v (vertex, 3 components) [0, 2] [-0.5, 1] [0, 1.5]",
                      "  material (cell, 1 component) [0, 30]", "boundary faces: 20", "non-manifold faces: 0",
                      "inverted cells: 0 (reoriented)", "skipped non-volume cells: 1"});
}

TEST(InfoCommand, DescribesALattice) {
  const CliResult r = vkvr("info " + test::testData("mesh/image.vtk").string());
  ASSERT_EQ(r.status, 0) << r.out;
  expectLines(r.out, {"format: vtk", "lattice: regular", "dimensions: 3 x 3 x 2", "samples: 18", "cells: 4",
                      "spacing: 0.5 1 2", "origin: 1 2 3", "axes: i (1, 0, 0) j (0, 1, 0) k (0, 0, 1)",
                      "bounds: x [1, 2] y [2, 4] z [3, 5]", "sample type: uint8",
                      "  density (vertex, 1 component, uint8) [0, 255]"});
  EXPECT_EQ(r.out.find("tets:"), std::string::npos) << r.out;  // a lattice, not split
}

TEST(InfoCommand, LatticeFormatsFromTheirExtensions) {
  const auto lattice = [](const std::string& name) { return test::testData("lattice/" + name).string(); };
  CliResult r = vkvr("info " + lattice("directions.nrrd"));
  expectLines(r.out, {"format: nrrd", "dimensions: 5 x 4 x 3", "origin: 10.5 -3 7.25", "sample type: int16",
                      "  scalar (vertex, 1 component, int16) [-32768, 32767]"});
  r = vkvr("info " + lattice("float32_big.nii.gz"));
  expectLines(r.out, {"format: nifti", "dimensions: 4 x 3 x 2", "sample type: float32",
                      "note: NIfTI: placed by the sform (aligned), coordinates in unstated units"});
  r = vkvr("info " + lattice("vtr_binary.vtr"));
  expectLines(r.out, {"format: vtr", "lattice: rectilinear",
                      "spacing: rectilinear (x [0, 2.25] y [-3, 4.5] z [-1, 10] along the axes)",
                      "axes: i (1, 0, 0) j (0, -1, 0) k (0, 0, 1)", "bounds: x [0, 2.25] y [-4.5, 3] z [-1, 10]",
                      "  f32x3 (vertex, 3 components, float32) [-1.5, 23.38] [0.1, 1e+30] [-0.0025, 24.12]",
                      "  cells (cell, 1 component, int32) [-2.14748e+09, 2.14748e+09]"});
  r = vkvr("info " + lattice("vti_ascii.vti"));
  expectLines(r.out, {"format: vti", "dimensions: 4 x 3 x 4", "spacing: 0.5 2 1.25", "origin: 3.5 -1 4",
                      "axes: i (0, 1, 0) j (-1, 0, 0) k (0, 0, 1)"});
  r = vkvr("info " + lattice("rle.slc"));
  expectLines(r.out, {"format: slc", "dimensions: 6 x 5 x 4", "spacing: 0.5 1 2", "sample type: uint8"});
}

TEST(InfoCommand, FormatFromTheExtensionOrTheOption) {
  expectLines(vkvr("info " + test::testData("mesh/mixed.inp").string()).out, {"format: ucd", "tets: 12"});
  const CliResult off = vkvr("info " + test::testData("mesh/two_tets.off").string());
  expectLines(off.out, {"format: off", "tets: 2", "inverted cells: 1 (reoriented)"});
  const auto renamed = test::writeTemp("mesh.dat", test::readText(test::testData("mesh/two_tets.off")));
  EXPECT_EQ(vkvr("info " + renamed.string()).status, 2);
  expectLines(vkvr("info --format off " + renamed.string()).out, {"tets: 2"});
}

TEST(InfoCommand, ReportsDegenerateCells) {
  const auto file = test::sharedData("torus_tets/torus.vtk");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "no shared data " << file;
  expectLines(vkvr("info " + file.string()).out,
              {"tets: 9186", "source cells: tetra 9216", "degenerate cells: 30 (30 zero-volume tets dropped)",
               "inverted cells: 4626 (reoriented)", "dropped cells: 30"});
}

TEST(InfoCommand, BadInputExitsTwoNamingFileAndLine) {
  std::string t = test::readText(test::testData("mesh/mixed.vtk"));
  t.replace(t.find("4 4 5 8 11"), 10, "4 4 5 8 99");
  const auto file = test::writeTemp("bad.vtk", t);
  const CliResult r = vkvr("info " + file.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find(file.string() + ": line 15: cell 3: point index 99 out of range"), std::string::npos) << r.out;
}

// Only the PLOT3D reader reads a solution file and options; for any other
// format they are errors, not ignored (they used to be).
TEST(InfoCommand, SolutionAndReaderOptionsOfANonPlot3dFormatAreErrors) {
  const std::string mesh = test::testData("mesh/mixed.vtk").string();
  const std::string q = test::testData("plot3d/single_be_f64.q").string();
  for (const auto& [args, message] :
       {std::pair{" --solution " + q, "--solution: applies to PLOT3D grids only, and " + mesh + " is read as vtk; "
                                      "drop --solution, or give --format plot3d"},
        {" --option iblank=no", "--option: applies to PLOT3D grids only"},
        {" --format vtk --option gamma=1.3", "drop --option\n"}}) {
    const CliResult r = vkvr("info " + mesh + args);
    EXPECT_EQ(r.status, 2) << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << r.out;
  }
  const std::string xyz = test::testData("plot3d/single_be_f64.xyz").string();
  const CliResult plot3d = vkvr("info " + xyz + " --solution " + q + " --option gamma=1.3");
  EXPECT_EQ(plot3d.status, 0) << plot3d.out;
}

TEST(InfoCommand, DescribesAnExrAndItsSpecAttributes) {
  ImageRGBA img(3, 2);
  const auto file = std::filesystem::temp_directory_path() / ("vkvr_info_" + std::to_string(::getpid()) + ".exr");
  writeExr(file, img, {{kSpecAttribute, "{\"spec_version\":1}"}, {kRendererAttribute, "exact"}, {"note", "x"}});
  const CliResult r = vkvr("info " + file.string());
  std::filesystem::remove(file);
  ASSERT_EQ(r.status, 0) << r.out;
  expectLines(r.out, {"format: exr", "size: 3 x 2", "vkvr.spec: {\"spec_version\":1}", "vkvr.renderer: exact",
                      "attribute note: x"});
}

}  // namespace
}  // namespace vkvr
