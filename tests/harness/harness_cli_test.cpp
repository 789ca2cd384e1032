// The harness CLI end to end: the built binary on constructed EXRs, its exit
// codes (0 gates hold, 1 a gate exceeded, 2 usage/input error) and its JSON.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <sys/wait.h>

#include "camera/camera.h"
#include "image/image.h"
#include "spec/spec.h"
#include "test_images.h"

namespace fs = std::filesystem;

#ifndef VKVR_HARNESS_CLI
#error "VKVR_HARNESS_CLI must name the harness binary"
#endif

namespace {

const fs::path kDir = vkvr::harness::testing::tempDir("cli");

struct CliRun {
  int status;
  std::string err, out;
};

CliRun harness(const std::string& args) {
  const std::string cmd = std::string(VKVR_HARNESS_CLI) + " " + args + " >" + (kDir / "out.txt").string() + " 2>" +
                          (kDir / "err.txt").string();
  const int raw = std::system(cmd.c_str());
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(kDir / "err.txt"), slurp(kDir / "out.txt")};
}

// B: the smooth benchmark in all three channels; A: B plus `bias` on its non-background pixels.
fs::path writePair(const std::string& name, float bias, int w = 48, int h = 40) {
  const cv::Mat b = vkvr::harness::testing::smoothBenchmark(w, h);
  vkvr::ImageRGBA ia(w, h), ib(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = b.at<float>(y, x);
      for (int c = 0; c < 3; ++c) {
        ib.at(x, y)[c] = v;
        ia.at(x, y)[c] = v > 0 ? v + bias : 0.0f;
      }
      ia.at(x, y)[3] = ib.at(x, y)[3] = 1.0f;
    }
  vkvr::writeExr(kDir / (name + "_a.exr"), ia, {{vkvr::kSpecAttribute, R"({"view": {"near": 0.5}})"}});
  vkvr::writeExr(kDir / (name + "_b.exr"), ib, {{vkvr::kSpecAttribute, R"({"view": {"near": 0.25}})"}});
  return kDir / name;
}

std::string pair(const fs::path& base) { return base.string() + "_a.exr " + base.string() + "_b.exr"; }

nlohmann::json readJson(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(HarnessCli, GatesHoldExitZeroAndJsonHasTheResults) {
  const fs::path base = writePair("bias", 0.03125f);
  const fs::path json = kDir / "bias.json";
  const CliRun r = harness("compare " + pair(base) + " --json " + json.string() + " --max bias.M_bias=0.05");
  ASSERT_EQ(0, r.status) << r.err << r.out;
  const nlohmann::json j = readJson(json);
  const int n = cv::countNonZero(vkvr::harness::testing::smoothBenchmark(48, 40) > 0);
  EXPECT_EQ(n, j["nonbackground_pixels"]);
  for (const char* ch : {"R", "G", "B", "combined"}) {
    EXPECT_EQ("bias", j["channels"][ch]["dominant"]);
    EXPECT_NEAR(0.03125, j["channels"][ch]["bias"]["M_bias"].get<double>(), 1e-6);
  }
  // The parameter that differs between the two images' specs is listed.
  ASSERT_EQ(1u, j["spec_diff"]["differences"].size());
  EXPECT_EQ("vkvr.spec/view/near", j["spec_diff"]["differences"][0]["key"]);
  EXPECT_NE(r.out.find("gate channels.R.bias.M_bias"), std::string::npos) << r.out;
}

TEST(HarnessCli, ExceededGateExitsOne) {
  const fs::path base = writePair("bias", 0.03125f);
  const CliRun r = harness("compare " + pair(base) + " --max bias.M_bias=0.01 --max structured.M_struc=1e9");
  EXPECT_EQ(1, r.status) << r.err << r.out;
  EXPECT_NE(r.out.find("EXCEEDED"), std::string::npos);
}

TEST(HarnessCli, InputAndUsageErrorsExitTwo) {
  const fs::path base = writePair("bias", 0.03125f);
  const fs::path small = writePair("small", 0.0f, 20, 20);
  // Size mismatch, naming both sizes.
  CliRun r = harness("compare " + base.string() + "_a.exr " + small.string() + "_b.exr");
  EXPECT_EQ(2, r.status);
  EXPECT_NE(r.err.find("48x40"), std::string::npos) << r.err;
  // Missing file, unknown gate key, malformed gate, bad filter, missing argument, unknown option.
  EXPECT_EQ(2, harness("compare " + base.string() + "_a.exr " + (kDir / "absent.exr").string()).status);
  EXPECT_EQ(2, harness("compare " + pair(base) + " --max structured.nothing=1").status);
  EXPECT_EQ(2, harness("compare " + pair(base) + " --max structured.M_struc").status);
  EXPECT_EQ(2, harness("compare " + pair(base) + " --filters median:plus4").status);
  EXPECT_EQ(2, harness("compare " + base.string() + "_a.exr").status);
  EXPECT_EQ(2, harness("compare " + pair(base) + " --no-such-option").status);
  // A truncated EXR.
  std::ifstream in(base.string() + "_b.exr", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(kDir / "cut.exr", std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
  r = harness("compare " + base.string() + "_a.exr " + (kDir / "cut.exr").string());
  EXPECT_EQ(2, r.status);
  EXPECT_NE(r.err.find("cut.exr"), std::string::npos) << r.err;
}

TEST(HarnessCli, NonFinitePixelsExitTwoWithCountAndPosition) {
  vkvr::ImageRGBA img(8, 8);
  img.at(5, 2)[1] = std::numeric_limits<float>::quiet_NaN();
  img.at(6, 7)[0] = std::numeric_limits<float>::infinity();
  vkvr::writeExr(kDir / "nan.exr", img, {});
  vkvr::writeExr(kDir / "zero.exr", vkvr::ImageRGBA(8, 8), {});
  const fs::path json = kDir / "nan.json";
  const CliRun r = harness("compare " + (kDir / "nan.exr").string() + " " + (kDir / "zero.exr").string() + " --json " +
                        json.string());
  EXPECT_EQ(2, r.status);
  EXPECT_NE(r.err.find("pixel (5, 2) channel G"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 NaN/Inf"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));  // nothing half-written
}

TEST(HarnessCli, SpecBackgroundDefinesTheMask) {
  // The torus example spec has a checkerboard background; images showing
  // exactly that background except a 10×10 patch have 100 non-background pixels.
  const fs::path spec = fs::path(VKVR_SOURCE_DIR) / "specs" / "torus.json";
  if (!fs::exists(fs::path(VKVR_SHARED_DATA) / "torus_tets" / "torus.vtk"))
    GTEST_SKIP() << "torus.json's data set is not in " << VKVR_SHARED_DATA;
  const vkvr::Spec s = vkvr::loadSpec(spec);
  ASSERT_EQ(vkvr::BackgroundType::Checkerboard, s.background.type);
  vkvr::ImageRGBA a(40, 40), b(40, 40);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const glm::dvec3 c = vkvr::backgroundColor(s.background, x, y);
      for (int k = 0; k < 3; ++k) a.at(x, y)[k] = b.at(x, y)[k] = float(c[k]);
    }
  for (int y = 12; y < 22; ++y)
    for (int x = 5; x < 15; ++x) a.at(x, y)[1] = 0.75f;
  vkvr::writeExr(kDir / "cb_a.exr", a, {});
  vkvr::writeExr(kDir / "cb_b.exr", b, {});
  const fs::path json = kDir / "cb.json";
  const std::string args = "compare " + (kDir / "cb_a.exr").string() + " " + (kDir / "cb_b.exr").string() +
                           " --json " + json.string();
  ASSERT_EQ(0, harness(args + " --spec " + spec.string()).status);
  EXPECT_EQ(100, readJson(json)["nonbackground_pixels"]);
  // Without the spec the background is black, so the grey squares count too.
  ASSERT_EQ(0, harness(args).status);
  EXPECT_GT(readJson(json)["nonbackground_pixels"].get<int>(), 100);
}

TEST(HarnessCli, ReportIsASelfContainedFolder) {
  const fs::path base = writePair("bias", 0.03125f);
  const fs::path dir = kDir / "report";
  const CliRun r = harness("compare " + pair(base) + " --report " + dir.string());
  ASSERT_EQ(0, r.status) << r.err;
  std::ifstream in(dir / "index.html");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string page = ss.str();
  EXPECT_NE(page.find("M_struc"), std::string::npos);
  EXPECT_NE(page.find("vkvr.spec/view/near"), std::string::npos);
  // Every referenced file is in the folder, and nothing points outside it.
  const std::regex ref("(src|href)=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(page.begin(), page.end(), ref); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[2];
    EXPECT_EQ(std::string::npos, target.find("://")) << target;
    EXPECT_TRUE(fs::exists(dir / target)) << target;
    ++images;
  }
  EXPECT_GT(images, 40);
  // No temporary folder is left beside it.
  for (const auto& e : fs::directory_iterator(kDir))
    EXPECT_EQ(std::string::npos, e.path().filename().string().find("report.tmp")) << e.path();
}
