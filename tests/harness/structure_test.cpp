#include "structure.h"

#include <gtest/gtest.h>

using namespace vkvr::harness;

TEST(StructuredDifference, IsNFMinusBiasOnNonBackground) {
  const float v[4] = {0.5f, 0.1f, 0.1f, 7.0f};
  const cv::Mat nf(1, 4, CV_32F, const_cast<float*>(v));
  cv::Mat mask(1, 4, CV_8U, cv::Scalar(255));
  mask.at<uchar>(0, 3) = 0;
  const cv::Mat sd = structuredDifference(nf, mask, 0.1);
  EXPECT_FLOAT_EQ(0.4f, sd.at<float>(0, 0));
  EXPECT_FLOAT_EQ(0.0f, sd.at<float>(0, 1));
  EXPECT_FLOAT_EQ(0.0f, sd.at<float>(0, 3));  // background stays 0
  const StructuredMetrics m = structuredMetrics(sd, mask);
  EXPECT_NEAR(0.4, m.M_struc, 1e-7);
  EXPECT_NEAR(0.4 / 3, m.mean, 1e-7);
  EXPECT_NEAR(std::sqrt(0.16 / 3), m.rms, 1e-7);
}
