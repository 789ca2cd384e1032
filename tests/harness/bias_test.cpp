#include "bias.h"

#include <gtest/gtest.h>

#include "noise.h"
#include "structure.h"
#include "test_images.h"
#include "verdict.h"

using namespace vkvr::harness;

TEST(Bias, ConstantOffsetIsRecoveredExactly) {
  // B on a 1/256 grid and an offset of 1/16 keep every sum exact in float.
  cv::Mat b = vkvr::harness::testing::smoothBenchmark(64, 48);
  b = b * 256.0;
  for (int i = 0; i < b.rows * b.cols; ++i) b.at<float>(i) = std::round(b.at<float>(i)) / 256.0f;
  cv::Mat mask = b > 0;
  cv::Mat a = b.clone();
  cv::add(a, cv::Scalar(0.0625), a, mask);
  cv::Mat d = a - b;
  const cv::Mat nf = noiseFilteredDifference(d, mask);
  const BiasMetrics m = biasMetrics(b, nf, mask);
  const int n = cv::countNonZero(mask);
  EXPECT_EQ(0.0625, m.M_bias);
  EXPECT_EQ(0.0625 * n, m.M_bias_overall);
  EXPECT_EQ(0.0625, m.M_bias2);
  EXPECT_EQ(size_t(n), m.n);
  // Nothing is left for noise or structure: all of it is bias.
  const cv::Mat sd = structuredDifference(nf, mask, m.M_bias);
  EXPECT_EQ(0.0, M_struc(sd, mask));
  EXPECT_EQ(0.0, M_noise(noiseImage(d, nf), mask));
  const Verdict v = classifyDifference(0.0, m.M_bias_overall, 0.0);
  EXPECT_EQ("bias", v.dominant);
  EXPECT_EQ(1.0, v.bias);
}

TEST(Bias, SignIsAMinusB) {
  const cv::Mat b(4, 4, CV_32F, cv::Scalar(0.5)), nf(4, 4, CV_32F, cv::Scalar(-0.125));
  const cv::Mat mask(4, 4, CV_8U, cv::Scalar(255));
  EXPECT_EQ(-0.125, M_bias(b, nf, mask));  // A darker than the benchmark
}

TEST(Bias, MedianOfMedians) {
  // B = 1..5 (median 3); NF shifts the top two values by +10: denoised 1 2 3 14 15, median 3.
  const float bv[5] = {1, 2, 3, 4, 5}, nv[5] = {0, 0, 0, 10, 10};
  const cv::Mat b(1, 5, CV_32F, const_cast<float*>(bv)), nf(1, 5, CV_32F, const_cast<float*>(nv));
  const BiasMetrics m = biasMetrics(b, nf, cv::Mat(1, 5, CV_8U, cv::Scalar(255)));
  EXPECT_EQ(3.0, m.median_b);
  EXPECT_EQ(3.0, m.median_a_denoised);
  EXPECT_EQ(0.0, m.M_bias);
  EXPECT_EQ(0.0, m.M_bias2);  // three of five NF values are 0
}

TEST(Bias, ModeOfNoiseFilteredDifference) {
  // 60 % of NF at 0.1 (± a little), the rest spread out; the mode is ~0.1.
  cv::Mat nf(1, 100, CV_32F);
  for (int i = 0; i < 100; ++i) nf.at<float>(i) = i < 60 ? 0.1f + 0.0001f * float(i % 3 - 1) : -0.5f + 0.01f * float(i);
  const double mode = M_bias2(nf, cv::Mat(1, 100, CV_8U, cv::Scalar(255)));
  EXPECT_NEAR(0.1, mode, 1e-6);
}
