// The interactive report's data (report_viewer.h): base64 by RFC 4648's test
// vectors, and the planes packed into the page read back bit for bit the way
// report_viewer.js reads them (base64, zlib, byte planes).
#include "report_viewer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "analysis.h"
#include "json_output.h"
#include "test_images.h"

namespace vkvr::harness {
namespace {

std::string between(const std::string& page, const std::string& open, const std::string& close) {
  const size_t start = page.find(open);
  EXPECT_NE(start, std::string::npos) << open;
  const size_t from = start + open.size();
  return page.substr(from, page.find(close, from) - from);
}

std::string unbase64(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = bits << 6 | uint32_t(alphabet.find(c));
    if ((count += 6) >= 8) out += char((bits >> (count -= 8)) & 0xff);
  }
  return out;
}

TEST(ReportViewer, Base64MatchesRfc4648) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},         {"f", "Zg=="},         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"}, {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [in, out] : vectors) EXPECT_EQ(out, base64(in)) << in;
  const std::string bytes("\x00\xff\x10\x80", 4);
  EXPECT_EQ(bytes, unbase64(base64(bytes)));
}

TEST(ReportViewer, PlanesReadBackBitForBit) {
  const int w = 23, h = 17;
  LoadedImage a, b;
  a.file = "a</script><b>.exr";  // a name that must not end the page's script
  b.file = "b.exr";
  const cv::Mat base = testing::smoothBenchmark(w, h);
  cv::Mat noise(h, w, CV_32F);
  cv::randn(noise, 0, 0.05);
  for (int k = 0; k < 3; ++k) {
    b.planes.push_back(base * (1.0 + 0.1 * k));
    a.planes.push_back(b.planes.back() + noise * (k + 1));
  }
  a.planes.push_back(cv::Mat(h, w, CV_32F, cv::Scalar(1)));
  b.planes.push_back(a.planes.back().clone());
  const Comparison c = compareImages(a, b, {});
  cv::Mat lines = cv::Mat::zeros(h, w, CV_8U);
  lines.at<uchar>(3, 4) = 255;
  const std::string page = viewerHtml(c, toJson(c), {{"dots", "one dot", {1, 2, 3}, lines}});

  const nlohmann::json manifest =
      nlohmann::json::parse(between(page, "<script type=\"application/json\" id=\"vkvr-manifest\">", "</script>"));
  EXPECT_EQ(w, manifest["width"]);
  EXPECT_EQ(h, manifest["height"]);
  ASSERT_EQ(1u, manifest["overlays"].size());
  EXPECT_EQ("dots", manifest["overlays"][0]["name"]);
  EXPECT_EQ((std::vector<int>{1, 2, 3}), manifest["overlays"][0]["rgb"].get<std::vector<int>>());
  const std::string result = between(page, "id=\"vkvr-result\">", "</script>");
  EXPECT_EQ(c.fileA, nlohmann::json::parse(result)["image_a"]);
  EXPECT_EQ(std::string::npos, result.find("</script>"));

  const std::string packed = unbase64(between(page, "id=\"vkvr-planes\">", "</script>"));
  std::string bytes(128 * size_t(w) * h, '\0');  // 22 float planes and 2 byte planes fit
  uLongf length = uLongf(bytes.size());
  ASSERT_EQ(Z_OK, uncompress(reinterpret_cast<Bytef*>(bytes.data()), &length,
                             reinterpret_cast<const Bytef*>(packed.data()), uLong(packed.size())));
  const size_t n = size_t(w) * h;
  auto plane = [&](const std::string& name) {
    for (const auto& p : manifest["planes"])
      if (p["name"] == name) return p;
    ADD_FAILURE() << "no plane " << name;
    return nlohmann::json();
  };
  auto floats = [&](const std::string& name) {
    const size_t offset = plane(name)["offset"];
    cv::Mat out(h, w, CV_32F);
    for (size_t i = 0; i < n; ++i) {
      unsigned char v[4];
      for (size_t k = 0; k < 4; ++k) v[k] = uchar(bytes[offset + k * n + i]);
      std::memcpy(out.ptr<float>() + i, v, 4);
    }
    return out;
  };
  auto same = [](const cv::Mat& x, const cv::Mat& y) { return std::memcmp(x.data, y.data, x.total() * 4) == 0; };
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_TRUE(same(c.channels[k].a, floats(std::string("A.") + kChannelNames[k]))) << k;
    EXPECT_TRUE(same(c.channels[k].b, floats(std::string("B.") + kChannelNames[k]))) << k;
  }
  for (const ChannelAnalysis& ch : c.channels) {
    EXPECT_TRUE(same(ch.D, floats("D." + ch.name))) << ch.name;
    EXPECT_TRUE(same(ch.NF, floats("NF." + ch.name))) << ch.name;
    EXPECT_TRUE(same(ch.X, floats("X." + ch.name))) << ch.name;
    EXPECT_TRUE(same(ch.SD, floats("SD." + ch.name))) << ch.name;
  }
  const size_t mask = plane("mask")["offset"], dots = plane(manifest["overlays"][0]["plane"])["offset"];
  EXPECT_EQ("u8", plane("mask")["type"]);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(c.mask.data[i] ? 1 : 0, bytes[mask + i]) << i;
    EXPECT_EQ(i == 3 * size_t(w) + 4 ? 1 : 0, bytes[dots + i]) << i;
  }
}

}  // namespace
}  // namespace vkvr::harness
