#include "difference.h"

#include <gtest/gtest.h>

using namespace vkvr::harness;

namespace {
std::vector<cv::Mat> planes(cv::Size s, cv::Scalar rgb) {
  return {cv::Mat(s, CV_32F, cv::Scalar(rgb[0])), cv::Mat(s, CV_32F, cv::Scalar(rgb[1])),
          cv::Mat(s, CV_32F, cv::Scalar(rgb[2]))};
}
}  // namespace

TEST(Difference, IsAMinusB) {
  const cv::Mat a(1, 2, CV_32F, cv::Scalar(0.75)), b(1, 2, CV_32F, cv::Scalar(0.25));
  const cv::Mat d = difference(a, b);
  EXPECT_FLOAT_EQ(0.5f, d.at<float>(0, 1));
}

TEST(NonBackgroundMask, PixelsDifferingFromBackgroundInAOrB) {
  const cv::Size s(4, 1);
  auto a = planes(s, {0, 0, 0}), b = planes(s, {0, 0, 0});
  a[1].at<float>(0, 1) = 0.2f;   // only A differs
  b[2].at<float>(0, 2) = 0.01f;  // only B differs
  const cv::Mat mask = nonBackgroundMask(a, b, backgroundPlanes(s, std::nullopt));
  EXPECT_EQ(0, mask.at<uchar>(0, 0));
  EXPECT_EQ(255, mask.at<uchar>(0, 1));
  EXPECT_EQ(255, mask.at<uchar>(0, 2));
  EXPECT_EQ(0, mask.at<uchar>(0, 3));
  // A tolerance of 0.05 makes the faint B pixel background.
  const cv::Mat tol = nonBackgroundMask(a, b, backgroundPlanes(s, std::nullopt), 0.05);
  EXPECT_EQ(0, tol.at<uchar>(0, 2));
  EXPECT_EQ(255, tol.at<uchar>(0, 1));
}

TEST(NonBackgroundMask, SolidAndCheckerboardSpecBackgrounds) {
  vkvr::BackgroundSpec solid;
  solid.color = {0.2, 0.3, 0.4};
  const cv::Size s(4, 4);
  auto bg = backgroundPlanes(s, solid);
  EXPECT_FLOAT_EQ(0.3f, bg[1].at<float>(2, 3));
  auto a = planes(s, {0.2, 0.3, 0.4}), b = planes(s, {0.2, 0.3, 0.4});
  EXPECT_EQ(0, cv::countNonZero(nonBackgroundMask(a, b, bg)));

  vkvr::BackgroundSpec checker;
  checker.type = vkvr::BackgroundType::Checkerboard;
  checker.color = {0, 0, 0};
  checker.color2 = {1, 1, 1};
  checker.square_size = 2;
  const auto cb = backgroundPlanes(s, checker);
  EXPECT_FLOAT_EQ(0.0f, cb[0].at<float>(0, 0));
  EXPECT_FLOAT_EQ(1.0f, cb[0].at<float>(0, 2));  // (x=2, y=0): next square
  EXPECT_FLOAT_EQ(0.0f, cb[0].at<float>(2, 2));
  // Images showing exactly the checkerboard are all background; a black pixel on a white square is not.
  std::vector<cv::Mat> img = {cb[0].clone(), cb[1].clone(), cb[2].clone()};
  img[0].at<float>(0, 2) = 0.0f;
  const cv::Mat m = nonBackgroundMask(img, cb, cb);
  EXPECT_EQ(1, cv::countNonZero(m));
  EXPECT_EQ(255, m.at<uchar>(0, 2));
}

TEST(Combined, IsTheMeanOfRGB) {
  auto p = planes({1, 1}, {0.3, 0.6, 0.9});
  EXPECT_NEAR(0.6f, combinedChannel(p).at<float>(0, 0), 1e-7);
}

TEST(Displays, ThePapersFourMethods) {
  const float v[3] = {0.25f, -0.75f, 0.0f};
  const cv::Mat d(1, 3, CV_32F, const_cast<float*>(v));
  const cv::Mat a = displayAbsolute(d), b = displayClamped(d), c = displayScaled(d), s = displaySigned(d);
  EXPECT_EQ(64, a.at<uchar>(0, 0));   // 0.25 · 255 = 63.75
  EXPECT_EQ(191, a.at<uchar>(0, 1));  // 0.75
  EXPECT_EQ(191, b.at<uchar>(0, 0));  // 0.25 + 0.5
  EXPECT_EQ(0, b.at<uchar>(0, 1));    // clamped to −0.5, + 0.5
  EXPECT_EQ(255, c.at<uchar>(0, 0));  // 0.25 / 0.5 + 0.5 = 1
  EXPECT_EQ(0, c.at<uchar>(0, 1));    // −1 clamped to 0
  EXPECT_EQ(128, c.at<uchar>(0, 2));  // no difference is mid grey
  EXPECT_EQ(cv::Vec3b(0, 0, 128), s.at<cv::Vec3b>(0, 0));  // positive: red (BGR)
  EXPECT_EQ(cv::Vec3b(255, 0, 0), s.at<cv::Vec3b>(0, 1));  // negative: blue
  EXPECT_EQ(cv::Vec3b(0, 0, 0), s.at<cv::Vec3b>(0, 2));
}
