#include "metrics.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace vkvr::harness;

TEST(AggregateMetrics, KnownValuesOverNonBackgroundPixels) {
  // |d| = 4 3 2 1 0 1 2 3; the ninth pixel (1000) is background and must count nowhere.
  const float v[9] = {-4, 3, -2, 1, 0, -1, 2, -3, 1000};
  const cv::Mat d(1, 9, CV_32F, const_cast<float*>(v));
  cv::Mat mask(1, 9, CV_8U, cv::Scalar(255));
  mask.at<uchar>(0, 8) = 0;
  const AggregateMetrics m = aggregateMetrics(d, mask);
  EXPECT_EQ(8u, m.n);
  EXPECT_DOUBLE_EQ(16.0, m.sum);
  EXPECT_DOUBLE_EQ(4.0, m.max);
  EXPECT_DOUBLE_EQ(2.0, m.mean);
  // Sorted 0 1 1 2 2 3 3 4; dropping two from each end leaves 1 2 2 3.
  EXPECT_DOUBLE_EQ(2.0, m.midmean);
  EXPECT_DOUBLE_EQ(2.0, m.median);
  EXPECT_DOUBLE_EQ(std::sqrt(44.0 / 8.0), m.rms);
  EXPECT_DOUBLE_EQ(44.0 / 8.0 - 4.0, m.variance);
  EXPECT_DOUBLE_EQ(std::sqrt(1.5), m.std);
  // Geometric mean of the seven non-zero values; the zero is left out and counted.
  EXPECT_NEAR(std::pow(4.0 * 3 * 2 * 1 * 1 * 2 * 3, 1.0 / 7.0), m.geomean, 1e-12);
  EXPECT_EQ(1u, m.zero_pixels);
}

TEST(AggregateMetrics, MidmeanDropsOutliersAndOddMedian) {
  // 1..7 plus an outlier 100: n = 9 -> q = 2; middle 3 4 5 6 7 -> 5; median 5.
  const float v[9] = {7, 1, 100, 3, 5, 2, 6, 4, 8};
  const cv::Mat d(1, 9, CV_32F, const_cast<float*>(v));
  const AggregateMetrics m = aggregateMetrics(d, cv::Mat(1, 9, CV_8U, cv::Scalar(255)));
  EXPECT_DOUBLE_EQ(5.0, m.midmean);
  EXPECT_DOUBLE_EQ(5.0, m.median);
  EXPECT_EQ(0u, m.zero_pixels);
}

TEST(AggregateMetrics, AllZeroAndEmpty) {
  const cv::Mat z = cv::Mat::zeros(3, 3, CV_32F);
  const AggregateMetrics m = aggregateMetrics(z, cv::Mat(3, 3, CV_8U, cv::Scalar(255)));
  EXPECT_EQ(0.0, m.geomean);
  EXPECT_EQ(9u, m.zero_pixels);
  EXPECT_EQ(0u, aggregateMetrics(z, cv::Mat::zeros(3, 3, CV_8U)).n);
}

TEST(Histogram, CountsAndClamping) {
  const Histogram h = histogram({-5.0f, 0.1f, 0.2f, 0.6f, 0.99f, 7.0f}, 0.0, 1.0, 2);
  ASSERT_EQ(2u, h.counts.size());
  EXPECT_EQ(3u, h.counts[0]);  // -5 clamped, 0.1, 0.2
  EXPECT_EQ(3u, h.counts[1]);  // 0.6, 0.99, 7 clamped
  EXPECT_DOUBLE_EQ(0.5, h.binWidth());
}

TEST(ColorNorms, RedAgainstBlack) {
  std::vector<cv::Mat> a(3), b(3);
  for (int k = 0; k < 3; ++k) a[k] = cv::Mat::zeros(1, 1, CV_32F), b[k] = cv::Mat::zeros(1, 1, CV_32F);
  a[0].at<float>(0, 0) = 1.0f;
  a[1].at<float>(0, 0) = 0.0f;
  b[2].at<float>(0, 0) = 0.0f;
  const ColorNorms c = colorNorms(a, b);
  EXPECT_FLOAT_EQ(1.0f, c.l2.at<float>(0, 0));
  EXPECT_FLOAT_EQ(1.0f, c.linf.at<float>(0, 0));
  // sRGB red is L*a*b* (53.24, 80.09, 67.20); black is (0, 0, 0).
  EXPECT_NEAR(std::sqrt(53.24 * 53.24 + 80.09 * 80.09 + 67.20 * 67.20), c.deltaE.at<float>(0, 0), 0.5);
  // L2 of (0.3, 0.4, 0) is 0.5, L∞ 0.4.
  a[0].at<float>(0, 0) = 0.3f;
  a[1].at<float>(0, 0) = 0.4f;
  const ColorNorms c2 = colorNorms(a, b);
  EXPECT_NEAR(0.5f, c2.l2.at<float>(0, 0), 1e-6);
  EXPECT_FLOAT_EQ(0.4f, c2.linf.at<float>(0, 0));
}
