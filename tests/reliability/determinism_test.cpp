// Determinism: the same spec renders to the same pixel bytes run after run,
// for the exact integrator across thread counts and for the PT renderer.
#include <cstring>

#include "image/image.h"
#include "reliability/reliability_util.h"

namespace vkvr::test {
namespace {

using Determinism = Scratch;

// The EXR's pixels as raw bytes (float32 RGBA), so -0 vs 0 or NaN payloads count too.
std::string pixelBytes(const fs::path& exr) {
  const ImageFile f = readExr(exr);
  std::string bytes(f.image.rgba.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), f.image.rgba.data(), bytes.size());
  return bytes;
}

fs::path render(const Scratch& s, const fs::path& spec, const std::string& name, const std::string& args) {
  const fs::path out = s.dir_ / name;
  const CliResult r = runVkvr("render " + spec.string() + " " + args + " -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  return out;
}

TEST_F(Determinism, ExactIsBitIdenticalAcrossRunsAndThreadCounts) {
  // 2 x 2 samples over a mesh of hexes, wedges and pyramids: many rays cross
  // faces, so any order dependence in the per-ray sums or the work split shows.
  nlohmann::json j = smallSpec(fs::path(VKVR_TEST_DATA) / "mesh/mixed.vtk", 96);
  j["image"]["samples_per_pixel"] = 2;
  const fs::path spec = writeSpec("spec.json", j);
  const std::string one = pixelBytes(render(*this, spec, "t1a.exr", "--method exact --threads 1"));
  const std::string oneAgain = pixelBytes(render(*this, spec, "t1b.exr", "--method exact --threads 1"));
  const std::string two = pixelBytes(render(*this, spec, "t2.exr", "--method exact --threads 2"));
  const std::string three = pixelBytes(render(*this, spec, "t3.exr", "--method exact --threads 3"));
  ASSERT_EQ(one.size(), size_t(96 * 96 * 4 * 4));
  EXPECT_TRUE(one == oneAgain);
  EXPECT_TRUE(one == two);
  EXPECT_TRUE(one == three);
  // The image is not trivially empty: some pixel has the volume in it.
  const ImageFile f = readExr(dir_ / "t1a.exr");
  float maxAlpha = 0;
  for (size_t i = 3; i < f.image.rgba.size(); i += 4) maxAlpha = std::max(maxAlpha, f.image.rgba[i]);
  EXPECT_GT(maxAlpha, 0.1f);
}

TEST_F(Determinism, PtIsBitIdenticalRunAfterRun) {
  const CliResult devices = runVkvr("devices");
  if (devices.status != 0) GTEST_SKIP() << "no Vulkan device: " << devices.out;
  const fs::path spec = writeSpec("spec.json", smallSpec(fs::path(VKVR_TEST_DATA) / "mesh/mixed.vtk", 96));
  const std::string a = pixelBytes(render(*this, spec, "a.exr", "--method pt"));
  const std::string b = pixelBytes(render(*this, spec, "b.exr", "--method pt"));
  ASSERT_EQ(a.size(), size_t(96 * 96 * 4 * 4));
  EXPECT_TRUE(a == b);
  const ImageFile f = readExr(dir_ / "a.exr");
  float maxAlpha = 0;
  for (size_t i = 3; i < f.image.rgba.size(); i += 4) maxAlpha = std::max(maxAlpha, f.image.rgba[i]);
  EXPECT_GT(maxAlpha, 0.1f);
}

}  // namespace
}  // namespace vkvr::test
