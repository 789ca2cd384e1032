#include "study.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "util/error.h"
#include "vk/context.h"

namespace vkvr::harness {
namespace {
namespace fs = std::filesystem;

TEST(Study, ParsesSweepsAndRefusesBadOnes) {
  const Sweep s = parseSweep("integration=exact,psi:16,gouraud");
  EXPECT_EQ(s.key, "integration");
  EXPECT_EQ(s.values, (std::vector<std::string>{"exact", "psi:16", "gouraud"}));
  EXPECT_THROW(parseSweep("integration"), InputError);
  EXPECT_THROW(parseSweep("=exact"), InputError);
  EXPECT_THROW(parseSweep("integration=bogus"), InputError);  // validated before rendering
  EXPECT_THROW(parseSweep("colour=red"), InputError);
}

TEST(Study, ClassifiesEachVariantAgainstTheExactBenchmark) {
  try {
    gpu::Context probe("");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  const fs::path out = fs::temp_directory_path() / ("vkvr-study-test-" + std::to_string(::getpid()));
  fs::remove_all(out);
  StudyOptions options;
  options.sweeps = {parseSweep("integration=exact,psi:64,gouraud")};
  const auto rows = runStudy(fs::path(VKVR_TEST_DATA) / "regression/cube_ortho.json", options, out);
  ASSERT_EQ(rows.size(), 3u);
  auto struc = [&](size_t i) { return rows[i].combined["structured"]["M_struc"].get<double>(); };
  auto maxDiff = [&](size_t i) { return rows[i].combined["aggregate"]["max"].get<double>(); };
  // All-exact PT agrees with the exact integrator to the issue-4 bound; a
  // fine Psi table is close; Gouraud colour interpolation is far off and
  // its difference is structured (it follows the mesh, not pixel noise).
  EXPECT_LE(maxDiff(0), 1e-4);
  EXPECT_EQ(rows[0].alignment, "none");
  EXPECT_LT(struc(1), 0.1 * struc(2));
  EXPECT_GT(maxDiff(2), 0.05);
  EXPECT_EQ(rows[2].dominant, "structured");
  for (const char* f : {"index.html", "table.csv", "table.json", "benchmark.exr", "plot_integration_M_struc.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  for (const auto& r : rows) EXPECT_TRUE(fs::exists(out / r.report)) << r.report;
  fs::remove_all(out);
}

// A spec whose method is raymarch sweeps the ray marcher's settings, from the
// spec's own (here a fixed step) as the base.
TEST(Study, SweepsTheRayMarchersSettingsFromTheSpecs) {
  try {
    gpu::Context probe("");
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no Vulkan device: " << e.what();
  }
  EXPECT_THROW(parseSweep("step=1vox"), InputError);  // not a PT setting
  EXPECT_NO_THROW(parseSweep("jitter=none,blue", "raymarch"));
  EXPECT_THROW(parseSweep("jitter=pink", "raymarch"), InputError);
  const fs::path out = fs::temp_directory_path() / ("vkvr-study-raymarch-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(fs::path(VKVR_TEST_DATA) / "regression/blobs_raymarch.json"));
  doc["dataset"]["grids"][0]["path"] = (fs::path(VKVR_TEST_DATA) / "regression/blobs.vtk").string();
  doc["renderer"]["approximations"] = {{"step", "1vox"}};
  doc["image"]["width"] = doc["image"]["height"] = 96;
  std::ofstream(out / "spec.json") << doc.dump();
  StudyOptions options;
  options.sweeps = {parseSweep("jitter=none,blue", "raymarch"), parseSweep("step=cells", "raymarch")};
  const auto rows = runStudy(out / "spec.json", options, out / "study");
  ASSERT_EQ(rows.size(), 3u);
  auto rms = [&](size_t i) { return rows[i].combined["aggregate"]["rms"].get<double>(); };
  EXPECT_EQ(rows[1].dominant, "noise");                             // jitter=blue
  EXPECT_LT(rms(1), rms(0));                                       // smaller than without jitter
  EXPECT_LE(rows[2].combined["aggregate"]["max"].get<double>(), 1e-4);  // step=cells: the exact benchmark
  for (const auto& r : rows) EXPECT_TRUE(fs::exists(out / "study" / r.report)) << r.report;
  fs::remove_all(out);
}

}  // namespace
}  // namespace vkvr::harness
