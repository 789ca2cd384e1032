#include "blobs.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

using namespace vkvr::harness;

TEST(Blobs, DrawnDiscsAreCountedMeasuredAndLocated) {
  cv::Mat sd = cv::Mat::zeros(120, 160, CV_32F);
  const cv::Point centres[5] = {{20, 20}, {70, 30}, {130, 25}, {40, 90}, {120, 95}};
  const float amp[5] = {0.3f, -0.3f, 0.15f, 0.3f, -0.08f};
  cv::Mat one = cv::Mat::zeros(sd.size(), CV_8U);
  cv::circle(one, {60, 60}, 7, 255, cv::FILLED);
  const int discPixels = cv::countNonZero(one);
  for (int i = 0; i < 5; ++i) cv::circle(sd, centres[i], 7, amp[i], cv::FILLED);
  // Specks of three pixels, below --min-blob-pixels = 5.
  sd(cv::Rect(100, 60, 3, 1)) = 0.5;
  const cv::Mat mask(sd.size(), CV_8U, cv::Scalar(255));
  const auto levels = findBlobs(sd, mask, {0.05, 0.1, 0.2, 0.4}, 5);
  ASSERT_EQ(4u, levels.size());
  EXPECT_EQ(5, levels[0].count);  // all five discs (|SD| ≥ 0.05)
  EXPECT_EQ(4, levels[1].count);  // the 0.08 disc drops out
  EXPECT_EQ(3, levels[2].count);  // and the 0.15 one
  EXPECT_EQ(0, levels[3].count);  // only the speck reaches 0.4, and it is too small
  for (const BlobRegion& r : levels[0].regions) {
    EXPECT_EQ(discPixels, r.pixels);
    EXPECT_EQ(15, r.bbox.width);
    bool near = false;
    for (int i = 0; i < 5; ++i)
      if (std::abs(r.centroid.x - centres[i].x) < 1e-9 && std::abs(r.centroid.y - centres[i].y) < 1e-9) {
        near = true;
        EXPECT_FLOAT_EQ(amp[i], r.peak);  // signed peak
      }
    EXPECT_TRUE(near) << r.centroid;
  }
  // With min 1 pixel the speck counts too.
  EXPECT_EQ(6, findBlobs(sd, mask, {0.05}, 1)[0].count);
}

TEST(Blobs, BackgroundPixelsNeverBelongToBlobs) {
  cv::Mat sd(10, 10, CV_32F, cv::Scalar(1.0));
  cv::Mat mask(10, 10, CV_8U, cv::Scalar(255));
  mask.col(5) = 0;  // cuts the image into two regions
  const auto levels = findBlobs(sd, mask, {0.5}, 1);
  EXPECT_EQ(2, levels[0].count);
  EXPECT_EQ(50, levels[0].regions[0].pixels);
  EXPECT_EQ(40, levels[0].regions[1].pixels);
  const cv::Mat labels = blobLabels(sd, mask, 0.5, 45);
  EXPECT_EQ(50, cv::countNonZero(labels));
}

TEST(Blobs, ListedRegionsAreCappedButCounted) {
  cv::Mat sd = cv::Mat::zeros(40, 40, CV_32F);
  for (int y = 0; y < 40; y += 4)
    for (int x = 0; x < 40; x += 4) sd.at<float>(y, x) = 1.0f;
  const auto levels = findBlobs(sd, cv::Mat(40, 40, CV_8U, cv::Scalar(255)), {0.5}, 1, 7);
  EXPECT_EQ(100, levels[0].count);
  EXPECT_EQ(7u, levels[0].regions.size());
}
