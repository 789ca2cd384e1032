// The alignment stage end to end on real renders.
#include "alignment_stage.h"

#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <gtest/gtest.h>

#include "image_loading.h"

namespace vkvr::harness {
namespace {

// Real renders (issue 6): the projected-tetrahedra renderer against the
// exact integrator, rendered at test time with the vkvr CLI and compared with
// the harness pipeline. On SPX, the seed paper's data set, at the spec's
// 256 x 256 the edge mask covers every pixel (coverage 1.00), so only the
// all-exact case is asserted there; on the 160-tet tetraMesh at 256 x 256
// edges are sparse enough (coverage 0.85) for the concentration to tell
// (docs/alignment.md, Real renders).
class RealRenders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir = std::filesystem::temp_directory_path() / ("vkvr_alignment_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir); }

  static std::filesystem::path spx() { return std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / "spx.json"; }
  static std::filesystem::path tetraMesh() {
    return std::filesystem::path(VKVR_TEST_DATA) / "alignment" / "tetramesh.json";
  }
  // tetraMesh (convex) with a notch cut out: non-convex.
  static std::filesystem::path notchedTetraMesh() {
    return std::filesystem::path(VKVR_TEST_DATA) / "alignment" / "tetramesh_notched.json";
  }

  // Renders specFile with `args` into dir/name.exr; false (with the command's output) on failure.
  static bool render(const std::filesystem::path& specFile, const std::string& name, const std::string& args,
                     std::string& log) {
    const std::string cmd = std::string(VKVR_CLI) + " render " + specFile.string() + " -o " +
                            (dir / (name + ".exr")).string() + " " + args + " > " + (dir / (name + ".log")).string() +
                            " 2>&1";
    const bool ok = std::system(cmd.c_str()) == 0;
    std::ifstream in(dir / (name + ".log"));
    log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return ok;
  }

  // The combined channel's alignment of PT with `approx` against exact, at
  // the spec's size or size x size; images are dir/<spec stem>[_<size>]_<approx>.exr
  // and dir/<spec stem>[_<size>]_exact.exr.
  static Alignment alignmentOf(const std::filesystem::path& specFile, const std::string& approx, int size = 0) {
    std::string log;
    const std::string stem = specFile.stem().string() + (size ? "_" + std::to_string(size) : std::string());
    const std::string sizeArgs = size ? " --width " + std::to_string(size) + " --height " + std::to_string(size) : "";
    if (!std::filesystem::exists(dir / (stem + "_exact.exr")) &&
        !render(specFile, stem + "_exact", "--method exact" + sizeArgs, log))
      ADD_FAILURE() << "exact render failed: " << log;
    std::string safe = stem + "_" + (approx.empty() ? "pt_all_exact" : approx);
    for (char& ch : safe)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    if (!render(specFile, safe, "--method pt" + (approx.empty() ? std::string() : " --approx " + approx) + sizeArgs,
                log)) {
      skipReason = "the PT renderer cannot run here: " + log;
      return {};
    }
    const Spec spec = loadSpec(specFile);
    CompareOptions options;
    options.background = spec.background;
    const Comparison c =
        compareImages(loadImage(dir / (safe + ".exr")), loadImage(dir / (stem + "_exact.exr")), options);
    const ComparisonAlignment a = alignComparison(c, spec, loadVolumes(spec));
    const Alignment& combined = a.channels[3];
    std::cout << "  " << safe << ": label " << toString(combined.label) << "  grid " << combined.scores.grid
              << " view " << combined.scores.view << " background " << combined.scores.background << " tf "
              << combined.scores.tf << "  coverage grid " << combined.coverage.grid << " tf " << combined.coverage.tf
              << "  concentration grid " << combined.concentration.grid << " tf " << combined.concentration.tf
              << "  grid interior " << combined.scores.gridInterior << " (coverage " << combined.coverage.gridInterior
              << ")"
              << "  RMS(SD)/RMS(B) " << combined.relativeRms << "\n";
    return combined;
  }

  static inline std::filesystem::path dir;
  static inline std::string skipReason;
};

TEST_F(RealRenders, AllExactIsNone) {
  // The PT renderer's float32 arithmetic against the exact integrator's
  // doubles: RMS(SD)/RMS(B) about 1.5e-6, below the 1e-5 floor.
  for (const std::filesystem::path& specFile : {spx(), tetraMesh(), notchedTetraMesh()}) {
    const Alignment a = alignmentOf(specFile, "");
    if (!skipReason.empty()) GTEST_SKIP() << skipReason;
    EXPECT_EQ(a.label, AlignmentLabel::None) << specFile;
    EXPECT_LT(a.relativeRms, AlignmentOptions().noneRelativeRms) << specFile;
  }
}

TEST_F(RealRenders, CentroidSortIsGridAligned) {
  // Centroid depth is not a visibility order, on a convex mesh (tetraMesh) as
  // on a non-convex one (the notched tetraMesh): where two cells are drawn in
  // the wrong order the difference covers the patch where their projections
  // overlap, bounded by projected edges. Measured: concentration grid 0.96 on
  // both (coverage 0.85) against tf 0.36 and 0.43, RMS(SD)/RMS(B) 4.5e-4 and
  // 5.2e-4.
  for (const std::filesystem::path& specFile : {tetraMesh(), notchedTetraMesh()}) {
    const Alignment a = alignmentOf(specFile, "sort=centroid");
    if (!skipReason.empty()) GTEST_SKIP() << skipReason;
    EXPECT_GT(a.relativeRms, 10 * AlignmentOptions().noneRelativeRms) << specFile;
    EXPECT_GT(a.concentration.grid, AlignmentOptions().concentrationThreshold) << specFile;
    EXPECT_EQ(a.label, AlignmentLabel::Grid) << specFile;
  }
}

TEST_F(RealRenders, GouraudIsGridAlignedWhereTheEdgesLeaveRoom) {
  // Gouraud shading interpolates each projected triangle's colour and opacity
  // linearly from the thick vertex: its error is smooth inside the triangles
  // and bends on their edges. At 1024 x 1024 tetraMesh's edges cover 0.37 of
  // the surroundings and the bends show on the interior edges (kink ratio
  // 1.61 there); the error is larger still next to the silhouette (background
  // ratio 1.71), which is made of mesh edges too, so the mesh explains both.
  // At 256 and 512 the edges leave too little room (docs/alignment.md).
  const Alignment a = alignmentOf(tetraMesh(), "integration=gouraud", 1024);
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_LT(a.coverage.gridInterior, AlignmentOptions().maxCoverage);
  EXPECT_GT(a.scores.gridInterior, AlignmentOptions().ratioThreshold);
  EXPECT_EQ(a.label, AlignmentLabel::Grid);
}

TEST_F(RealRenders, PreClassificationIsTfAlignedOnSpx) {
  // tf=pre interpolates the corners' colours and extinctions without
  // splitting at breakpoints: the error sits in the cells a breakpoint
  // crosses, around its iso-contours. Measured on SPX at 256 x 256:
  // concentration tf 0.83 (coverage 0.78), RMS(SD)/RMS(B) 2.3e-2; grid
  // coverage 1.00 leaves the grid no say. (Scene-dependent: 0.65 at 512 x 512,
  // 0.18 to 0.50 on tetraMesh, post and torus; docs/alignment.md.)
  const Alignment a = alignmentOf(spx(), "tf=pre");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_GT(a.coverage.grid, AlignmentOptions().maxConcentrationCoverage);
  EXPECT_GT(a.concentration.tf, AlignmentOptions().concentrationThreshold);
  EXPECT_EQ(a.label, AlignmentLabel::Tf);
}

#ifdef VKVR_HARNESS_CLI
TEST_F(RealRenders, CliWritesAlignmentJsonAndCells) {
  const Alignment a = alignmentOf(spx(), "integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  const std::filesystem::path json = dir / "gouraud.json", cells = dir / "gouraud.vtu";
  const std::string cmd = std::string(VKVR_HARNESS_CLI) + " compare " + (dir / "spx_integration_gouraud.exr").string() +
                          " " + (dir / "spx_exact.exr").string() + " --spec " + spx().string() + " --json " +
                          json.string() + " --cells-out " + cells.string() + " > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& structured = j.at("channels").at("combined").at("structured");
  // The CLI's JSON carries what the library computed.
  EXPECT_EQ(structured.at("alignment").at("label"), toString(a.label));
  EXPECT_DOUBLE_EQ(structured.at("alignment").at("scores").at("grid").get<double>(), a.scores.grid);
  int regions = 0;
  for (const auto& level : structured.at("blobs"))
    for (const auto& region : level.at("regions")) {
      ++regions;
      EXPECT_TRUE(region.contains("alignment"));
      EXPECT_GT(region.at("cells").at("count").get<int>(), 0);
    }
  EXPECT_GT(regions, 0);
  std::ifstream vtu(cells);
  std::string first;
  std::getline(vtu, first);
  EXPECT_EQ(first, "<?xml version=\"1.0\"?>");
}
#endif

}  // namespace
}  // namespace vkvr::harness
