#include "image_loading.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "image/image.h"
#include "test_images.h"
#include "util/error.h"

using namespace vkvr::harness;
using vkvr::harness::testing::tempDir;

TEST(LoadImage, Png8BitIsScaledAndReorderedToRGB) {
  const auto file = tempDir("load") / "eight.png";
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(0, 128, 255));  // B = 0, G = 128, R = 255
  ASSERT_TRUE(cv::imwrite(file.string(), bgr));
  const LoadedImage img = loadImage(file);
  ASSERT_EQ(4u, img.planes.size());
  EXPECT_EQ(cv::Size(3, 2), img.size());
  EXPECT_FLOAT_EQ(1.0f, img.planes[0].at<float>(1, 2));
  EXPECT_FLOAT_EQ(128.0f / 255.0f, img.planes[1].at<float>(1, 2));
  EXPECT_FLOAT_EQ(0.0f, img.planes[2].at<float>(1, 2));
  EXPECT_FLOAT_EQ(1.0f, img.planes[3].at<float>(1, 2));  // no alpha: opaque
}

TEST(LoadImage, Png16BitGreyAndTiff) {
  const auto dir = tempDir("load");
  cv::Mat grey(2, 2, CV_16U, cv::Scalar(65535));
  grey.at<uint16_t>(0, 0) = 32768;
  ASSERT_TRUE(cv::imwrite((dir / "grey16.png").string(), grey));
  const LoadedImage g = loadImage(dir / "grey16.png");
  EXPECT_FLOAT_EQ(32768.0f / 65535.0f, g.planes[0].at<float>(0, 0));
  EXPECT_FLOAT_EQ(g.planes[0].at<float>(0, 0), g.planes[2].at<float>(0, 0));
  EXPECT_FLOAT_EQ(1.0f, g.planes[1].at<float>(1, 1));
  cv::Mat rgba16(1, 1, CV_16UC4, cv::Scalar(0, 0, 65535, 0));
  ASSERT_TRUE(cv::imwrite((dir / "rgba16.tif").string(), rgba16));
  const LoadedImage t = loadImage(dir / "rgba16.tif");
  EXPECT_FLOAT_EQ(1.0f, t.planes[0].at<float>(0, 0));
  EXPECT_FLOAT_EQ(0.0f, t.planes[3].at<float>(0, 0));
}

TEST(LoadImage, ExrKeepsFloatsAndAttributes) {
  const auto file = tempDir("load") / "float.exr";
  vkvr::ImageRGBA img(2, 2);
  img.at(1, 0)[0] = 1.5f;
  img.at(1, 0)[3] = 0.25f;
  vkvr::writeExr(file, img, {{vkvr::kSpecAttribute, "{}"}});
  const LoadedImage l = loadImage(file);
  EXPECT_EQ(1.5f, l.planes[0].at<float>(0, 1));
  EXPECT_EQ(0.25f, l.planes[3].at<float>(0, 1));
  EXPECT_EQ("{}", l.attributes.at(vkvr::kSpecAttribute));
}

TEST(LoadImage, NonFinitePixelsAreReportedWithCountAndFirstPosition) {
  const auto file = tempDir("load") / "nan.exr";
  vkvr::ImageRGBA img(5, 4);
  img.at(3, 1)[2] = std::numeric_limits<float>::quiet_NaN();
  img.at(1, 2)[0] = std::numeric_limits<float>::infinity();
  img.at(4, 3)[1] = -std::numeric_limits<float>::infinity();
  vkvr::writeExr(file, img, {});
  try {
    loadImage(file);
    FAIL() << "NaN accepted";
  } catch (const vkvr::InputError& e) {
    EXPECT_EQ(file.string(), e.file());
    EXPECT_EQ("pixel (3, 1) channel B", e.where());
    EXPECT_NE(std::string(e.what()).find("3 NaN/Inf"), std::string::npos) << e.what();
  }
}

TEST(LoadImage, MissingAndUnreadableFiles) {
  EXPECT_THROW(loadImage(tempDir("load") / "absent.png"), vkvr::InputError);
  const auto junk = tempDir("load") / "junk.png";
  std::ofstream(junk) << "not a png";
  EXPECT_THROW(loadImage(junk), vkvr::InputError);
}
