// `vkvr render` end to end (renderer/cmd/render_cmd.cpp): an option the chosen
// method would not read is an error, exit 2, naming the option, the method and
// what to use instead, and nothing is written (before issue 23 each of these
// cases wrote an exact image and exited 0); where an option applies it still
// works; --verbose prints the start-up parts and the first frame beside the
// steady state.
#include <regex>

#include "image/image.h"
#include "reliability/reliability_util.h"

namespace vkvr::test {
namespace {

using RenderCommand = Scratch;

bool hasVulkan() { return runVkvr("devices").status == 0; }

// Exit 2, every part of the message present, no image.
void expectRefused(const CliResult& r, const fs::path& out, std::initializer_list<std::string> parts) {
  EXPECT_EQ(r.status, 2) << r.out;
  for (const std::string& p : parts) EXPECT_NE(r.out.find(p), std::string::npos) << "'" << p << "' not in: " << r.out;
  EXPECT_FALSE(fs::exists(out)) << "an image was written: " << r.out;
}

TEST_F(RenderCommand, ApproxWithTheSpecsDefaultMethodSaysToAddMethodPt) {
  const fs::path spec = writeSpec("spec.json", smallSpec()), out = path("out.exr");  // no renderer: method exact
  expectRefused(runVkvr("render " + spec.string() + " -o " + out.string() + " --approx integration=gouraud"), out,
                {"--approx: applies to --method pt", "method exact (the spec's renderer.method", "add --method pt"});
}

TEST_F(RenderCommand, ApproxAndDeviceWithMethodExactAreErrors) {
  const fs::path spec = writeSpec("spec.json", smallSpec()), out = path("out.exr");
  const std::string render = "render " + spec.string() + " -o " + out.string();
  // The issue's case: both dropped, the user believing they rendered Gouraud.
  expectRefused(runVkvr(render + " --method exact --approx integration=gouraud --device 3"), out,
                {"--approx: applies to --method pt", "this render is --method exact", "drop --approx, or use --method pt"});
  expectRefused(runVkvr(render + " --method exact --device 3"), out,
                {"--device: applies to --method pt", "drop --device, or use --method pt"});
  expectRefused(runVkvr(render + " --device 0"), out, {"--device: applies to --method pt", "add --method pt"});
}

TEST_F(RenderCommand, ThreadsWithMethodPtIsAnError) {
  const fs::path spec = writeSpec("spec.json", smallSpec()), out = path("out.exr");
  expectRefused(runVkvr("render " + spec.string() + " -o " + out.string() + " --method pt --threads 2"), out,
                {"--threads: applies to --method exact", "this render is --method pt",
                 "drop --threads, or use --method exact"});
}

TEST_F(RenderCommand, SpecApproximationsThatTheMethodWouldIgnoreAreErrors) {
  nlohmann::json j = smallSpec();
  j["renderer"] = {{"approximations", {{"integration", "gouraud"}}}};  // method exact by default
  const fs::path exactSpec = writeSpec("exact.json", j), out = path("out.exr");
  const CliResult check = runVkvr("spec check " + exactSpec.string());
  expectLocatedError(check, exactSpec);
  EXPECT_NE(check.out.find("/renderer/approximations: approximations apply to method pt"), std::string::npos)
      << check.out;
  expectRefused(runVkvr("render " + exactSpec.string() + " -o " + out.string()), out, {"/renderer/approximations"});

  // A pt spec's settings, with the method overridden to exact on the command line.
  j["renderer"]["method"] = "pt";
  const fs::path ptSpec = writeSpec("pt.json", j);
  EXPECT_EQ(runVkvr("spec check " + ptSpec.string()).status, 0);
  expectRefused(runVkvr("render " + ptSpec.string() + " -o " + out.string() + " --method exact"), out,
                {"/renderer/approximations: apply to method pt", "--method exact would ignore them"});
}

TEST_F(RenderCommand, OptionsStillWorkWhereTheyApply) {
  const fs::path spec = writeSpec("spec.json", smallSpec());
  const CliResult exact = runVkvr("render " + spec.string() + " -o " + path("exact.exr").string() + " --threads 1");
  EXPECT_EQ(exact.status, 0) << exact.out;
  if (!hasVulkan()) GTEST_SKIP() << "no Vulkan device";
  const CliResult pt = runVkvr("render " + spec.string() + " -o " + path("pt.exr").string() +
                               " --method pt --device 0 --approx integration=gouraud");
  ASSERT_EQ(pt.status, 0) << pt.out;
  const ImageFile img = readExr(path("pt.exr"));
  const auto settings = nlohmann::json::parse(img.attributes.at(kRendererAttribute));
  EXPECT_EQ(settings["approximations"]["integration"], "gouraud");
}

TEST_F(RenderCommand, VerbosePrintsTheStartUpPartsAndTheFirstFrameBesideTheSteadyState) {
  if (!hasVulkan()) GTEST_SKIP() << "no Vulkan device";
  const fs::path spec = writeSpec("spec.json", smallSpec());
  const CliResult r = runVkvr("render " + spec.string() + " -o " + path("pt.exr").string() + " --method pt --verbose");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string ms = R"(\d+\.\d ms)";
  const std::vector<std::string> lines = {
      "load: spec " + ms + ", mesh " + ms + R"( \(12 cells\))",
      "Vulkan start-up: instance " + ms + ", device " + ms,
      R"(pipeline cache: .*(, read| not read \(.*\)), now \d+ bytes of driver data)",
      "first frame " + ms + R"(: pipeline creation \d+\.\d \(beside the sort and setup; waited for \d+\.\d\), sort )"
          R"(\d+\.\d, setup -?\d+\.\d, classify \d+\.\d, rasterize)",
      "steady frame \\(the same frame again\\) " + ms +
          R"(: pipeline creation \d+\.\d \(beside the sort and setup; waited for \d+\.\d\),)",
      "shader compilation at the first dispatch and draw: about -?" + ms};
  for (const std::string& line : lines)
    EXPECT_TRUE(std::regex_search(r.out, std::regex(line))) << "no line matching '" << line << "' in:\n" << r.out;
}

// A lit spec renders with method pt (directional lights and headlights are
// exact there: tests/vk/pt_shading_test.cpp); a point light is refused, exit
// 2, naming the light, and nothing is written.
TEST_F(RenderCommand, MethodPtShadesHeadlightsAndRefusesPointLights) {
  if (!hasVulkan()) GTEST_SKIP() << "no Vulkan device";
  nlohmann::json j = smallSpec();
  j["lighting"] = {{"model", "phong"}, {"ambient", {0.2, 0.2, 0.2}}, {"lights", {{{"type", "headlight"}}}}};
  const fs::path lit = writeSpec("lit.json", j), out = path("lit.exr");
  const CliResult r = runVkvr("render " + lit.string() + " -o " + out.string() + " --method pt");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_TRUE(fs::exists(out));
  j["lighting"]["lights"].push_back({{"type", "point"}, {"position", {0, 0, 5}}});
  const fs::path point = writeSpec("point.json", j), pointOut = path("point.exr");
  expectRefused(runVkvr("render " + point.string() + " -o " + pointOut.string() + " --method pt"), pointOut,
                {"/lighting/lights/1/type", "point light", "use method exact"});
}

}  // namespace
}  // namespace vkvr::test
