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
// exact integrator on SPX, the seed paper's data set, rendered at test time
// with the vkvr CLI and compared with the harness pipeline. Only the all-exact
// case is asserted: at the spec's 256 x 256 the SPX edge mask covers every
// pixel (coverage 0.99997), so grid scores are uninformative there, and
// psi:16 differs by an RMS of 1.5e-5 only (docs/alignment.md, Known limits).
class RealRenders : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    specFile = std::filesystem::path(VKVR_SOURCE_DIR) / "specs" / "spx.json";
    dir = std::filesystem::temp_directory_path() / ("vkvr_alignment_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(dir); }

  // Renders with `args` into dir/name.exr; false (with the command's output) on failure.
  static bool render(const std::string& name, const std::string& args, std::string& log) {
    const std::string cmd = std::string(VKVR_CLI) + " render " + specFile.string() + " -o " +
                            (dir / (name + ".exr")).string() + " " + args + " > " + (dir / (name + ".log")).string() +
                            " 2>&1";
    const bool ok = std::system(cmd.c_str()) == 0;
    std::ifstream in(dir / (name + ".log"));
    log.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return ok;
  }

  static Alignment alignmentOf(const std::string& approx) {
    std::string log;
    if (!std::filesystem::exists(dir / "exact.exr") && !render("exact", "--method exact", log))
      ADD_FAILURE() << "exact render failed: " << log;
    const std::string name = approx.empty() ? "pt_all_exact" : approx;
    std::string safe = name;
    for (char& ch : safe)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    if (!render(safe, "--method pt" + (approx.empty() ? std::string() : " --approx " + approx), log)) {
      skipReason = "the PT renderer cannot run here: " + log;
      return {};
    }
    const Spec spec = loadSpec(specFile);
    CompareOptions options;
    options.background = spec.background;
    const Comparison c =
        compareImages(loadImage(dir / (safe + ".exr")), loadImage(dir / "exact.exr"), options);
    const ComparisonAlignment a = alignComparison(c, spec, loadVolumes(spec));
    const Alignment& combined = a.channels[3];
    std::cout << "  " << name << ": label " << toString(combined.label) << "  grid " << combined.scores.grid
              << " view " << combined.scores.view << " background " << combined.scores.background << " tf "
              << combined.scores.tf << "  coverage grid " << combined.coverage.grid << " tf " << combined.coverage.tf
              << "  rms(SD) " << c.channels[3].structured.rms << "\n";
    return combined;
  }

  static inline std::filesystem::path specFile, dir;
  static inline std::string skipReason;
};

TEST_F(RealRenders, AllExactIsNone) {
  const Alignment a = alignmentOf("");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  EXPECT_EQ(a.label, AlignmentLabel::None);
}

#ifdef VKVR_HARNESS_CLI
TEST_F(RealRenders, CliWritesAlignmentJsonAndCells) {
  const Alignment a = alignmentOf("integration=gouraud");
  if (!skipReason.empty()) GTEST_SKIP() << skipReason;
  const std::filesystem::path json = dir / "gouraud.json", cells = dir / "gouraud.vtu";
  const std::string cmd = std::string(VKVR_HARNESS_CLI) + " compare " + (dir / "integration_gouraud.exr").string() +
                          " " + (dir / "exact.exr").string() + " --spec " + specFile.string() + " --json " +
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
