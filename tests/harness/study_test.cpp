#include "study.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "image/image.h"
#include "util/error.h"
#include "vk/context.h"

namespace vkvr::harness {
namespace {
namespace fs = std::filesystem;

// Why no Vulkan device can be opened ("" when one can).
std::string noVulkan() {
  try {
    gpu::Context probe("");
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

// An empty scratch folder for one test's study.
fs::path scratch(const std::string& name) {
  const fs::path out = fs::temp_directory_path() / ("vkvr-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(out);
  return out;
}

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
  if (const std::string why = noVulkan(); !why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const fs::path out = scratch("study-test");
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

// Each variant's frame is timed warm: rendered once untimed (that frame pays
// for pipeline creation and shader compilation), then `frames` times, and
// frame_ms is the median of those; the frames are counted, not timed.
TEST(Study, RendersEachVariantOnceUntimedThenItsTimedFrames) {
  if (const std::string why = noVulkan(); !why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const fs::path out = scratch("study-frames");
  StudyOptions options;
  options.sweeps = {parseSweep("integration=exact,gouraud"), parseSweep("sort=centroid")};
  options.frames = 4;
  std::vector<StudyFrame> frames;
  options.onFrame = [&](const StudyFrame& f) { frames.push_back(f); };
  const auto rows = runStudy(fs::path(VKVR_TEST_DATA) / "regression/cube_ortho.json", options, out);
  ASSERT_EQ(rows.size(), 3u);
  ASSERT_EQ(frames.size(), 3u * (1 + 4));
  for (size_t v = 0; v < rows.size(); ++v) {
    const StudyFrame* f = &frames[5 * v];
    EXPECT_EQ(f[0].label, rows[v].label);
    EXPECT_FALSE(f[0].timed) << rows[v].label << ": the first frame is not timed";
    EXPECT_EQ(rows[v].firstFrameMs, f[0].ms);
    std::vector<double> timed;
    for (int k = 1; k <= 4; ++k) {
      EXPECT_EQ(f[k].label, rows[v].label);
      EXPECT_TRUE(f[k].timed);
      timed.push_back(f[k].ms);
    }
    std::sort(timed.begin(), timed.end());
    EXPECT_EQ(rows[v].frameMs, timed[2]);  // the median (the upper one of an even count)
    // The study's wall per variant, split: its frames' wall holds every frame.
    double framesMs = f[0].ms;
    for (double ms : timed) framesMs += ms;
    EXPECT_GE(rows[v].renderMs, framesMs);
    EXPECT_GT(rows[v].compareMs, 0.0);
    EXPECT_GT(rows[v].outputMs, 0.0);
  }
  EXPECT_EQ(rows[2].label, "sort=centroid");
  // The table says which time is which.
  const std::string csv = [&] {
    std::ifstream in(out / "table.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_EQ(csv.rfind("key,value,first_frame_ms,frame_ms,", 0), 0u) << csv;
  std::ifstream html(out / "index.html");
  const std::string index((std::istreambuf_iterator<char>(html)), {});
  EXPECT_NE(index.find("frame ms (warm, median of 4)"), std::string::npos);
  EXPECT_NE(index.find("first frame ms (with compilation)"), std::string::npos);
  fs::remove_all(out);

  options.frames = 2;
  EXPECT_THROW(runStudy(fs::path(VKVR_TEST_DATA) / "regression/cube_ortho.json", options, out), InputError);
}

// The spec's own settings are the variants' base (they used to be dropped):
// each variant changes one setting from them.
TEST(Study, VariantsStartFromTheSpecsSettings) {
  if (const std::string why = noVulkan(); !why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  const fs::path out = scratch("study-base");
  fs::create_directories(out);
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(fs::path(VKVR_TEST_DATA) / "regression/cube_ortho.json"));
  doc["dataset"]["grids"][0]["path"] = (fs::path(VKVR_TEST_DATA) / "regression/cube.vtk").string();
  doc["image"] = {{"width", 32}, {"height", 32}};
  doc["renderer"] = {{"method", "pt"}, {"approximations", {{"sort", "centroid"}}}};
  const fs::path spec = out / "spec.json";
  std::ofstream(spec) << doc.dump();
  StudyOptions options;
  options.sweeps = {parseSweep("integration=gouraud")};
  const auto rows = runStudy(spec, options, out / "study");
  ASSERT_EQ(rows.size(), 1u);
  const ImageFile variant = readExr(out / "study/variants/integration_gouraud/image.exr");
  const auto used = nlohmann::json::parse(variant.attributes.at(kSpecAttribute))["renderer"]["approximations"];
  EXPECT_EQ(used, nlohmann::json({{"integration", "gouraud"}, {"sort", "centroid"}}));
  const auto resolved = nlohmann::json::parse(variant.attributes.at(kRendererAttribute))["approximations"];
  EXPECT_EQ(resolved["sort"], "centroid");
  EXPECT_EQ(resolved["integration"], "gouraud");
  fs::remove_all(out);
}

// A spec whose method is raymarch sweeps the ray marcher's settings, from the
// spec's own (here a fixed step) as the base.
TEST(Study, SweepsTheRayMarchersSettingsFromTheSpecs) {
  if (const std::string why = noVulkan(); !why.empty()) GTEST_SKIP() << "no Vulkan device: " << why;
  EXPECT_THROW(parseSweep("step=1vox"), InputError);  // not a PT setting
  EXPECT_NO_THROW(parseSweep("jitter=none,blue", "raymarch"));
  EXPECT_THROW(parseSweep("jitter=pink", "raymarch"), InputError);
  EXPECT_NO_THROW(parseSweep("surface_step=exact,last_sample", "raymarch"));
  const fs::path out = scratch("study-raymarch");
  fs::create_directories(out);
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(fs::path(VKVR_TEST_DATA) / "regression/blobs_raymarch.json"));
  doc["dataset"]["grids"][0]["path"] = (fs::path(VKVR_TEST_DATA) / "regression/blobs.vtk").string();
  doc["renderer"]["approximations"] = {{"step", "1vox"}};
  doc["image"]["width"] = doc["image"]["height"] = 96;
  std::ofstream(out / "spec.json") << doc.dump();
  StudyOptions options;
  options.sweeps = {parseSweep("surface_step=last_sample", "raymarch")};  // no objects to stop at: refused first
  EXPECT_THROW(runStudy(out / "spec.json", options, out / "study"), InputError);
  options.sweeps = {parseSweep("jitter=none,blue", "raymarch"), parseSweep("step=cells", "raymarch")};
  const auto rows = runStudy(out / "spec.json", options, out / "study");
  ASSERT_EQ(rows.size(), 3u);
  auto rms = [&](size_t i) { return rows[i].combined["aggregate"]["rms"].get<double>(); };
  EXPECT_EQ(rows[1].dominant, "noise");                                 // jitter=blue
  EXPECT_LT(rms(1), rms(0));                                            // smaller than without jitter
  EXPECT_LE(rows[2].combined["aggregate"]["max"].get<double>(), 1e-4);  // step=cells: the exact benchmark
  const auto header = nlohmann::json::parse(readExr(out / "study/variants/step_cells/image.exr").attributes.at(kRendererAttribute));
  EXPECT_EQ(header["method"], "raymarch");
  for (const auto& r : rows) EXPECT_TRUE(fs::exists(out / "study" / r.report)) << r.report;
  fs::remove_all(out);
}

}  // namespace
}  // namespace vkvr::harness
