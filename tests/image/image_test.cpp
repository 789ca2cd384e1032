#include "image/image.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "util/error.h"

namespace fs = std::filesystem;
using vkvr::ImageRGBA;

namespace {

fs::path tempDir() {
  fs::path d = fs::temp_directory_path() / ("vkvr_image_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

// Values chosen to exercise every bit pattern class a renderer produces:
// denormals, values above 1, negative zero, and random mantissas.
ImageRGBA testImage(int w, int h) {
  ImageRGBA img(w, h);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.5f, 2.0f);
  for (float& v : img.rgba) v = u(rng);
  img.rgba[0] = std::numeric_limits<float>::denorm_min();
  img.rgba[1] = -0.0f;
  img.rgba[2] = 1e30f;
  return img;
}

void expectBitwiseEqual(const ImageRGBA& a, const ImageRGBA& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.rgba.size(), b.rgba.size());
  EXPECT_EQ(0, std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)));
}

}  // namespace

TEST(Exr, RoundTripKeepsPixelsAndAttributesBitForBit) {
  const fs::path file = tempDir() / "round.exr";
  const ImageRGBA img = testImage(37, 23);  // odd sizes: no tile/line alignment luck
  const std::string spec = R"({"spec_version": 1, "image": {"width": 37, "height": 23}, "unicode": "\u00e9"})";
  writeExr(file, img, {{vkvr::kSpecAttribute, spec}, {vkvr::kRendererAttribute, "exact"}});
  const vkvr::ImageFile back = vkvr::readExr(file);
  expectBitwiseEqual(img, back.image);
  ASSERT_TRUE(back.attributes.count(vkvr::kSpecAttribute));
  EXPECT_EQ(spec, back.attributes.at(vkvr::kSpecAttribute));
  EXPECT_EQ("exact", back.attributes.at(vkvr::kRendererAttribute));
  // No temporary is left beside the target.
  int files = 0;
  for (const auto& e : fs::directory_iterator(file.parent_path()))
    if (e.path().filename().string().rfind("round.exr", 0) == 0) ++files;
  EXPECT_EQ(1, files);
}

TEST(Exr, TruncatedFileIsInputErrorNamingTheFile) {
  const fs::path file = tempDir() / "full.exr";
  writeExr(file, testImage(64, 64), {});
  std::ifstream in(file, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Cut in the header, in the offset table and in the pixel data.
  for (size_t keep : {size_t(10), size_t(400), bytes.size() / 2, bytes.size() - 7}) {
    const fs::path cut = tempDir() / ("cut" + std::to_string(keep) + ".exr");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(keep));
    try {
      vkvr::readExr(cut);
      ADD_FAILURE() << "truncated to " << keep << " bytes was accepted";
    } catch (const vkvr::InputError& e) {
      EXPECT_EQ(cut.string(), e.file());
      EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos);
    }
  }
}

TEST(Exr, MissingAndMalformedFilesAreInputErrors) {
  EXPECT_THROW(vkvr::readExr(tempDir() / "does_not_exist.exr"), vkvr::InputError);
  const fs::path junk = tempDir() / "junk.exr";
  std::ofstream(junk) << "this is not an OpenEXR file at all, just some text\n";
  EXPECT_THROW(vkvr::readExr(junk), vkvr::InputError);
}

TEST(Exr, WriteToMissingFolderIsInputError) {
  EXPECT_THROW(writeExr(tempDir() / "no" / "such" / "x.exr", testImage(2, 2), {}), vkvr::InputError);
}

TEST(PngPreview, ClampsAndRounds) {
  ImageRGBA img(2, 1);
  const float px0[4] = {-1.0f, 0.5f, 2.0f, 1.0f}, px1[4] = {0.2f, 1.0f, 0.0f, 0.0f};
  std::copy(px0, px0 + 4, img.at(0, 0));
  std::copy(px1, px1 + 4, img.at(1, 0));
  const fs::path file = tempDir() / "preview.png";
  vkvr::writePngPreview(file, img);
  const cv::Mat back = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(CV_8UC3, back.type());
  const cv::Vec3b a = back.at<cv::Vec3b>(0, 0), b = back.at<cv::Vec3b>(0, 1);
  EXPECT_EQ(cv::Vec3b(255, 128, 0), a);  // BGR of clamped (0, 0.5, 1)
  EXPECT_EQ(cv::Vec3b(0, 255, 51), b);   // 0.2 * 255 = 51
}
