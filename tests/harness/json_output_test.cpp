#include "json_output.h"

#include <gtest/gtest.h>

#include "test_images.h"

using namespace vkvr::harness;

namespace {
LoadedImage fromChannel(const cv::Mat& c, const std::string& name) {
  LoadedImage l;
  l.file = name;
  l.planes = {c.clone(), c.clone(), c.clone(), cv::Mat(c.size(), CV_32F, cv::Scalar(1))};
  return l;
}
}  // namespace

TEST(Json, StableKeyLayout) {
  const cv::Mat b = vkvr::harness::testing::smoothBenchmark(40, 30);
  cv::Mat a = b.clone();
  cv::add(a, cv::Scalar(0.01), a, b > 0);
  const Comparison c = compareImages(fromChannel(a, "a.exr"), fromChannel(b, "b.exr"), CompareOptions{});
  const nlohmann::json j = toJson(c);
  EXPECT_EQ(cv::countNonZero(b > 0), j["nonbackground_pixels"].get<int>());
  for (const char* ch : {"R", "G", "B", "combined"}) {
    const auto& x = j["channels"][ch];
    for (const char* k : {"sum", "max", "mean", "midmean", "geomean", "median", "rms", "std", "variance"})
      EXPECT_TRUE(x["aggregate"][k].is_number()) << ch << " aggregate." << k;
    EXPECT_TRUE(x["noise"]["M_noise"].is_number());
    EXPECT_TRUE(x["noise"].contains("snr"));
    for (const char* k : {"M_bias", "M_bias_overall", "M_bias2"}) EXPECT_TRUE(x["bias"][k].is_number()) << k;
    EXPECT_TRUE(x["structured"]["M_struc"].is_number());
    ASSERT_TRUE(x["structured"]["blobs"].is_array());
    EXPECT_EQ(kDefaultBlobThresholds.size(), x["structured"]["blobs"].size());
    for (const auto& level : x["structured"]["blobs"]) {
      EXPECT_TRUE(level["threshold"].is_number());
      EXPECT_TRUE(level["count"].is_number());
      EXPECT_TRUE(level["regions"].is_array());
    }
    EXPECT_TRUE(x["structured"]["alignment"].is_object());  // reserved for the alignment classification
    EXPECT_EQ("bias", x["dominant"]);
    EXPECT_NEAR(0.01, x["bias"]["M_bias"].get<double>(), 1e-6);
  }
  EXPECT_EQ("median:plus3,alpha0.5:plus3", j["options"]["filters"]);
  EXPECT_TRUE(j["color"]["delta_e"]["mean"].is_number());
  EXPECT_TRUE(j["spec_diff"]["differences"].is_array());
}
