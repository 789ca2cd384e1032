#include "noise.h"

#include <gtest/gtest.h>

#include <random>

#include "test_images.h"

using namespace vkvr::harness;
using vkvr::harness::testing::fullMask;

TEST(Noise, IsolatedSpikeIsAllNoise) {
  cv::Mat d = cv::Mat::zeros(9, 9, CV_32F);
  d.at<float>(4, 4) = 1.0f;
  const cv::Mat mask = fullMask(d.size());
  const cv::Mat nf = noiseFilteredDifference(d, mask);
  EXPECT_EQ(0, cv::countNonZero(nf));
  const cv::Mat x = noiseImage(d, nf);
  EXPECT_DOUBLE_EQ(1.0, M_noise(x, mask));
  // SNR = ΣB / M_noise over non-background pixels.
  const cv::Mat b(9, 9, CV_32F, cv::Scalar(0.5));
  EXPECT_DOUBLE_EQ(81 * 0.5, *signalToNoise(b, mask, 1.0));
  EXPECT_FALSE(signalToNoise(b, mask, 0.0).has_value());
}

TEST(Noise, MNoiseSumsOnlyNonBackground) {
  const float v[4] = {0.5f, -0.25f, 9.0f, 0.0f};
  cv::Mat x(1, 4, CV_32F, const_cast<float*>(v)), mask(1, 4, CV_8U, cv::Scalar(255));
  mask.at<uchar>(0, 2) = 0;
  EXPECT_DOUBLE_EQ(0.75, M_noise(x, mask));
}

TEST(NoiseDistribution, NormalNoiseLooksNormal) {
  std::mt19937 rng(11);
  std::normal_distribution<float> g(0.0f, 0.05f);
  cv::Mat x(256, 256, CV_32F);
  for (int i = 0; i < x.rows * x.cols; ++i) x.at<float>(i) = g(rng);
  const NoiseDistribution d = noiseDistribution(x, fullMask(x.size()));
  EXPECT_NEAR(0.05, d.std, 0.001);
  EXPECT_NEAR(0.0, d.excess_kurtosis, 0.1);
  EXPECT_NEAR(0.0, d.skewness, 0.05);
  EXPECT_LT(d.ks_normal, 0.01);
  EXPECT_GT(d.ks_uniform, 0.04);
}

TEST(NoiseDistribution, UniformNoiseLooksUniform) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-0.1f, 0.1f);
  cv::Mat x(256, 256, CV_32F);
  for (int i = 0; i < x.rows * x.cols; ++i) x.at<float>(i) = u(rng);
  const NoiseDistribution d = noiseDistribution(x, fullMask(x.size()));
  EXPECT_NEAR(-1.2, d.excess_kurtosis, 0.05);
  EXPECT_LT(d.ks_uniform, 0.01);
  EXPECT_GT(d.ks_normal, 0.04);
  EXPECT_EQ(64u, d.histogram.counts.size());
}

TEST(NoiseTiles, LocateNoiseAndSkipBackgroundTiles) {
  cv::Mat x = cv::Mat::zeros(64, 64, CV_32F), mask = fullMask({64, 64});
  x(cv::Rect(0, 0, 32, 32)) = 0.1;  // noise only in the top-left quadrant
  mask(cv::Rect(32, 32, 32, 32)) = 0;  // bottom-right is background
  const NoiseTiles t = noiseTiles(x, mask, 2);
  EXPECT_NEAR(0.1, t.meanAbs.at<double>(0, 0), 1e-6);
  EXPECT_EQ(0.0, t.meanAbs.at<double>(0, 1));
  EXPECT_EQ(0.0, t.meanAbs.at<double>(1, 0));
  EXPECT_TRUE(std::isnan(t.meanAbs.at<double>(1, 1)));
  // Three tiles with means 0.1, 0, 0: std/mean = sqrt(2).
  EXPECT_NEAR(std::sqrt(2.0), t.variation, 1e-6);
}
