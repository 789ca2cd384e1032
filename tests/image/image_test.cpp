#include "image/image.h"

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <string>
#include <vector>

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

// A hand-built EXR after "The OpenEXR File Layout" (openexr.com), independent
// of OpenEXR's writer: single part, scanline, NO_COMPRESSION, one chunk per
// line, channels in alphabetical order. Tests edit the header before bytes().
struct HandBuiltExr {
  struct Attribute {
    std::string name, type, value;
  };
  static std::string le32(uint32_t v) {
    return {char(v & 0xff), char(v >> 8 & 0xff), char(v >> 16 & 0xff), char(v >> 24 & 0xff)};
  }
  // name, pixel type (1 HALF, 2 FLOAT), xSampling, ySampling
  static std::string channel(const std::string& name, uint32_t type, uint32_t xs = 1, uint32_t ys = 1) {
    return name + '\0' + le32(type) + le32(0) + le32(xs) + le32(ys);
  }
  static std::string box(int x0, int y0, int x1, int y1) {
    return le32(uint32_t(x0)) + le32(uint32_t(y0)) + le32(uint32_t(x1)) + le32(uint32_t(y1));
  }

  int width = 3, height = 2;
  uint32_t version = 2;
  // A as HALF 1.0 (0x3c00); B, G, R as FLOAT 0.25, 0.5, 0.75.
  std::vector<Attribute> header = {
      {"channels", "chlist", channel("A", 1) + channel("B", 2) + channel("G", 2) + channel("R", 2) + '\0'},
      {"compression", "compression", std::string(1, '\0')},
      {"dataWindow", "box2i", box(0, 0, 2, 1)},
      {"displayWindow", "box2i", box(0, 0, 2, 1)},
      {"lineOrder", "lineOrder", std::string(1, '\0')},
      {"pixelAspectRatio", "float", le32(0x3f800000)},
      {"screenWindowCenter", "v2f", le32(0) + le32(0)},
      {"screenWindowWidth", "float", le32(0x3f800000)}};

  // Byte offset of header attribute i in the file.
  size_t offsetOf(size_t i) const {
    size_t at = 8;
    for (size_t k = 0; k < i; ++k) at += header[k].name.size() + header[k].type.size() + 6 + header[k].value.size();
    return at;
  }
  std::string bytes() const {
    std::string out = le32(20000630) + le32(version);
    for (const auto& a : header) out += a.name + '\0' + a.type + '\0' + le32(uint32_t(a.value.size())) + a.value;
    out += '\0';
    std::string line;
    for (int x = 0; x < width; ++x) line += std::string("\x00\x3c", 2);
    for (uint32_t bits : {0x3e800000u, 0x3f000000u, 0x3f400000u})  // B, G, R
      for (int x = 0; x < width; ++x) line += le32(bits);
    const size_t table = out.size(), block = 8 + line.size();
    for (int y = 0; y < height; ++y) out += le32(uint32_t(table + 8 * size_t(height) + size_t(y) * block)) + le32(0);
    for (int y = 0; y < height; ++y) out += le32(uint32_t(y)) + le32(uint32_t(line.size())) + line;
    return out;
  }
  fs::path write(const std::string& name) const {
    const fs::path file = tempDir() / name;
    const std::string b = bytes();
    std::ofstream(file, std::ios::binary).write(b.data(), std::streamsize(b.size()));
    return file;
  }
};

// readExr must refuse `exr` with an InputError naming the file, at byte `at`,
// with a message containing `expected`.
void expectRefused(const HandBuiltExr& exr, const std::string& name, size_t at, const std::string& expected) {
  const fs::path file = exr.write(name);
  try {
    vkvr::readExr(file);
    ADD_FAILURE() << name << " was accepted";
  } catch (const vkvr::InputError& e) {
    EXPECT_EQ(file.string(), e.file());
    EXPECT_EQ("byte " + std::to_string(at), e.where()) << e.what();
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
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

// readExr reads 256 lines at a time: a tall image crosses several bands.
TEST(Exr, TallImageRoundTripsAcrossReadBands) {
  const fs::path file = tempDir() / "tall.exr";
  const ImageRGBA img = testImage(5, 777);
  writeExr(file, img, {});
  const vkvr::ImageFile back = vkvr::readExr(file);
  expectBitwiseEqual(img, back.image);
  EXPECT_EQ(back.image.rgba.size(), back.image.rgba.capacity());  // grown to exactly the image
}

// A 10 KB file whose offset table is valid for a 4096 x 65536 DWAB image (256
// chunks of 256 lines, all pointing at one garbage chunk): refused when the
// first band fails to decode, having allocated one band, not 4 GB.
TEST(Exr, HugeWindowWithUndecodableChunksIsAnInputError) {
  HandBuiltExr exr;
  exr.height = 256;  // chunks written
  exr.header[1].value = std::string(1, '\x09');  // DWAB_COMPRESSION, 256 lines per chunk
  exr.header[2].value = HandBuiltExr::box(0, 0, 4095, 65535);
  exr.header[3].value = exr.header[2].value;
  const fs::path file = exr.write("dwab.exr");
  try {
    vkvr::readExr(file);
    ADD_FAILURE() << "accepted";
  } catch (const vkvr::InputError& e) {
    EXPECT_EQ(file.string(), e.file());
  }
  rusage usage{};
  ::getrusage(RUSAGE_SELF, &usage);
  EXPECT_LT(usage.ru_maxrss, 1L << 20) << "peak RSS (KB): the 4 GB image was allocated";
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

TEST(ExrHeaderWalk, HandBuiltHalfAndFloatScanlineFileReads) {
  const vkvr::ImageFile back = vkvr::readExr(HandBuiltExr{}.write("hand.exr"));
  ASSERT_EQ(3, back.image.width);
  ASSERT_EQ(2, back.image.height);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const float* p = back.image.at(x, y);
      EXPECT_EQ(0.75f, p[0]);
      EXPECT_EQ(0.5f, p[1]);
      EXPECT_EQ(0.25f, p[2]);
      EXPECT_EQ(1.0f, p[3]);
    }
}

// OpenEXR 3.1 reads 16 bytes for a box2i whatever its size says and takes
// the rest for the next attribute (fuzz_exr: a dataWindow claiming 80 bytes
// made it take spec text for a string size and allocate 2 GB).
TEST(ExrHeaderWalk, FixedSizeAttributeWithAnotherSizeIsRefusedAtItsOffset) {
  HandBuiltExr exr;
  exr.header[2].value += std::string(64, 'x');
  expectRefused(exr, "box80.exr", exr.offsetOf(2), "attribute 'dataWindow' of type box2i has size 80 (16 expected)");
  exr = HandBuiltExr{};
  exr.header[4].value = "ab";
  expectRefused(exr, "order2.exr", exr.offsetOf(4), "lineOrder has size 2 (1 expected)");
}

TEST(ExrHeaderWalk, TiledDeepAndMultipartFilesAreRefused) {
  for (uint32_t flag : {0x200u, 0x800u, 0x1000u}) {
    HandBuiltExr exr;
    exr.version = 2 | flag;
    expectRefused(exr, "flag" + std::to_string(flag) + ".exr", 4, "only single-part scanline");
  }
}

TEST(ExrHeaderWalk, ChannelsOtherThanFullResolutionHalfOrFloatRgbaAreRefused) {
  const std::string rest = HandBuiltExr::channel("B", 2) + HandBuiltExr::channel("G", 2) +
                           HandBuiltExr::channel("R", 2) + '\0';
  HandBuiltExr exr;
  const size_t list = exr.offsetOf(0) + std::strlen("channels") + std::strlen("chlist") + 6;
  exr.header[0].value = HandBuiltExr::channel("A", 2) + rest.substr(0, rest.size() - 1) +
                        HandBuiltExr::channel("Z", 2) + '\0';
  expectRefused(exr, "z.exr", list + 4 * 18, "channel 'Z' (type 2, sampling 1x1)");
  exr.header[0].value = HandBuiltExr::channel("A", 0) + rest;  // UINT
  expectRefused(exr, "uint.exr", list, "channel 'A' (type 0, sampling 1x1)");
  exr.header[0].value = HandBuiltExr::channel("A", 2, 2, 1) + rest;
  expectRefused(exr, "sampled.exr", list, "channel 'A' (type 2, sampling 2x1)");
  exr.header[0].value = HandBuiltExr::channel("A", 2) + HandBuiltExr::channel("B", 2) + '\0';
  expectRefused(exr, "nocolour.exr", list, "missing colour channel 'R'");
}

TEST(ExrHeaderWalk, MissingRequiredAttributeIsRefused) {
  HandBuiltExr exr;
  exr.header.erase(exr.header.begin() + 3);  // displayWindow
  expectRefused(exr, "nodisplay.exr", exr.offsetOf(exr.header.size()),
                "no attribute 'displayWindow' of type box2i");
}

TEST(ExrHeaderWalk, VariableSizeAttributesMustFillTheirSize) {
  HandBuiltExr exr;
  exr.header.push_back({"names", "stringvector", HandBuiltExr::le32(2) + "ab" + HandBuiltExr::le32(1000) + "c"});
  expectRefused(exr, "strings.exr", exr.offsetOf(exr.header.size() - 1) + std::strlen("names") + std::strlen("stringvector") + 6 + 6,
                "string vector entry runs past");
  exr.header.back() = {"preview", "preview", HandBuiltExr::le32(100) + HandBuiltExr::le32(100) + "rgba"};
  expectRefused(exr, "preview.exr", exr.offsetOf(exr.header.size() - 1),
                "preview image of 100x100 pixels does not fill its attribute size 12");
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
