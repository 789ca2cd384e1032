// The harness CLI end to end: the built binary on constructed EXRs, its exit
// codes (0 gates hold, 1 a gate exceeded, 2 usage/input error) and its JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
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

TEST(HarnessCli, ReportIsOneSelfContainedPage) {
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
  // Every picture is embedded; the one link is the JSON beside the page.
  // Attributes found by a plain scan: libstdc++'s std::regex recurses once per
  // character matched and overflows the stack on the pictures' data URIs
  // (under AddressSanitizer's larger frames).
  int images = 0;
  for (const std::string name : {"src", "href"}) {
    const std::string key = name + "=\"";
    for (size_t at = page.find(key); at != std::string::npos; at = page.find(key, at + 1)) {
      const size_t begin = at + key.size(), end = page.find('"', begin);
      ASSERT_NE(std::string::npos, end) << name << " at " << at;
      const std::string target = page.substr(begin, end - begin);
      EXPECT_EQ(std::string::npos, target.find("://")) << target;
      if (name == "src") {
        EXPECT_EQ(0u, target.rfind("data:image/png;base64,", 0)) << target.substr(0, 40);
        ++images;
      } else {
        EXPECT_TRUE(fs::exists(dir / target)) << target;
      }
    }
  }
  EXPECT_GT(images, 40);
  // The interactive viewer's data and script are in the page.
  for (const char* id : {"id=\"vkvr-viewer\"", "id=\"vkvr-manifest\"", "id=\"vkvr-planes\"", "id=\"vkvr-result\""})
    EXPECT_NE(page.find(id), std::string::npos) << id;
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  EXPECT_EQ((std::vector<std::string>{"index.html", "result.json"}), files);
  // No temporary folder is left beside it.
  for (const auto& e : fs::directory_iterator(kDir))
    EXPECT_EQ(std::string::npos, e.path().filename().string().find("report.tmp")) << e.path();
}

namespace {

// Folder A and folder B with the pairs one (A brighter by 1/32), two (equal)
// and, when `orphan`, three in A only.
std::pair<fs::path, fs::path> writeFolders(const std::string& name, bool orphan) {
  const fs::path a = kDir / (name + "_A"), b = kDir / (name + "_B");
  fs::remove_all(a), fs::remove_all(b);
  fs::create_directories(a), fs::create_directories(b);
  for (const auto& [pairName, bias] : {std::pair{"one", 0.03125f}, {"two", 0.0f}}) {
    const fs::path base = writePair(pairName, bias);
    fs::copy_file(base.string() + "_a.exr", a / (std::string(pairName) + ".exr"));
    fs::copy_file(base.string() + "_b.exr", b / (std::string(pairName) + ".exr"));
  }
  if (orphan) fs::copy_file(a / "one.exr", a / "three.exr");
  return {a, b};
}

}  // namespace

TEST(HarnessCli, FolderPairGivesOneSummaryAndAnExitStatusOverAll) {
  const auto [a, b] = writeFolders("folders", false);
  const fs::path out = kDir / "summary", csv = kDir / "summary.csv", json = kDir / "summary.json";
  CliRun r = harness("compare " + a.string() + " " + b.string() + " --report " + out.string() + " --csv " +
                     csv.string() + " --json " + json.string() + " --max bias.M_bias=0.05");
  ASSERT_EQ(0, r.status) << r.err << r.out;
  EXPECT_NE(r.out.find("[2/2] two.exr: ok"), std::string::npos) << r.out;
  const nlohmann::json summary = readJson(json);
  ASSERT_EQ(2u, summary["pairs"].size());
  EXPECT_EQ("one.exr", summary["pairs"][0]["name"]);
  EXPECT_EQ(0, summary["exit_status"]);
  // Each pair's result is what `harness compare A B --json` writes for it.
  const fs::path single = kDir / "one.json";
  ASSERT_EQ(0, harness("compare " + (a / "one.exr").string() + " " + (b / "one.exr").string() + " --json " +
                       single.string()).status);
  EXPECT_EQ(readJson(single)["channels"], summary["pairs"][0]["result"]["channels"]);
  EXPECT_NEAR(0.03125, summary["pairs"][0]["result"]["channels"]["combined"]["bias"]["M_bias"].get<double>(), 1e-6);
  // The CSV: a header and one row per pair; the index links every pair's report.
  std::ifstream in(csv);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(3u, lines.size());
  EXPECT_EQ(0u, lines[0].rfind("name,status,a,b,nonbackground_pixels,rms", 0)) << lines[0];
  EXPECT_EQ(0u, lines[2].rfind("two.exr,ok,", 0)) << lines[2];
  std::ifstream html(out / "index.html");
  std::stringstream page;
  page << html.rdbuf();
  for (const auto& p : summary["pairs"]) {
    const std::string report = p["report"];
    EXPECT_NE(page.str().find("href=\"" + report + "\""), std::string::npos) << report;
    EXPECT_TRUE(fs::exists(out / report)) << report;
  }
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));

  // A gate exceeded by one pair: exit 1, the pair marked.
  r = harness("compare " + a.string() + " " + b.string() + " --json " + json.string() + " --max bias.M_bias=0.01");
  EXPECT_EQ(1, r.status) << r.err << r.out;
  EXPECT_EQ("exceeded", readJson(json)["pairs"][0]["status"]);
  EXPECT_EQ("ok", readJson(json)["pairs"][1]["status"]);
  // A file without its counterpart: the others are still compared, exit 2.
  const auto [a3, b3] = writeFolders("orphan", true);
  r = harness("compare " + a3.string() + " " + b3.string() + " --json " + json.string());
  EXPECT_EQ(2, r.status) << r.err << r.out;
  const nlohmann::json withOrphan = readJson(json);
  ASSERT_EQ(3u, withOrphan["pairs"].size());
  EXPECT_EQ("three.exr", withOrphan["pairs"][1]["name"]);
  EXPECT_EQ("error", withOrphan["pairs"][1]["status"]);
  EXPECT_NE(withOrphan["pairs"][1]["error"].get<std::string>().find("only in"), std::string::npos);
  EXPECT_EQ("ok", withOrphan["pairs"][2]["status"]);
  // A bad gate key is a usage error before anything is written.
  fs::remove(json);
  EXPECT_EQ(2, harness("compare " + a.string() + " " + b.string() + " --json " + json.string() +
                       " --max nothing.here=1").status);
  EXPECT_FALSE(fs::exists(json));
}

TEST(HarnessCli, PairListIsReadRelativeToItsFolderAndBadLinesAreNamed) {
  const auto [a, b] = writeFolders("list", false);
  const fs::path list = kDir / "pairs.txt", json = kDir / "list.json";
  std::ofstream(list) << "# under test, benchmark\n" << a.filename().string() << "/one.exr\t"
                      << b.filename().string() << "/one.exr\n\n"
                      << (a / "two.exr").string() << " " << (b / "two.exr").string() << "  # absolute\n";
  const CliRun r = harness("compare --pairs " + list.string() + " --json " + json.string());
  ASSERT_EQ(0, r.status) << r.err << r.out;
  EXPECT_EQ(2u, readJson(json)["pairs"].size());
  std::ofstream(list) << "one.exr\n";
  const CliRun bad = harness("compare --pairs " + list.string());
  EXPECT_EQ(2, bad.status);
  EXPECT_NE(bad.err.find("line 1"), std::string::npos) << bad.err;
  // Both forms at once, or a folder beside a file, are usage errors.
  EXPECT_EQ(2, harness("compare " + pair(writePair("bias", 0.0f)) + " --pairs " + list.string()).status);
  EXPECT_EQ(2, harness("compare " + a.string() + " " + (b / "one.exr").string()).status);
}
