// The pipeline cache on disk (renderer/vk/pipeline_cache.h): a file that is
// missing, not a cache, truncated, corrupt, or written for another device is
// never given to the driver; rendering works as before and the image is the
// same; the next save replaces the file with one a later run accepts; a cache
// folder that cannot be written costs nothing but the saving.
#include "vk/pipeline_cache.h"

#include <cstdlib>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "vk/context.h"
#include "vk/pt_test_scenes.h"

namespace vkvr::test {
namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
void writeFile(const fs::path& p, const std::string& bytes) { std::ofstream(p, std::ios::binary) << bytes; }

// The documented file format, written independently of the implementation:
// "VKVRPC01", the data's size and FNV-1a hash (uint64, little-endian), the data.
std::string cacheFile(const std::string& data) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  std::string out = "VKVRPC01";
  for (uint64_t v : {uint64_t(data.size()), h})
    for (int i = 0; i < 8; ++i) out += char(v >> (8 * i));
  return out + data;
}

class PipelineCacheFile : public ::testing::Test {
 protected:
  void SetUp() override {
    VKVR_REQUIRE_VULKAN();
    folder_ = fs::temp_directory_path() / ("vkvr-pipeline-cache-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  // A small frame through a renderer whose cache lives in folder_/vkvr.
  ImageRGBA render() const {
    pt::PtRenderer r("", pt::FramebufferAccess::Auto, folder_ / "vkvr");
    EXPECT_EQ(r.pipelineCache().file().parent_path(), folder_ / "vkvr");
    Spec spec = cubeSpec(Projection::Orthographic, 24);
    spec.transfer_function.points = {point(-1, {0.2, 0.5, 0.9}, 0.6), point(1, {0.9, 0.4, 0.1}, 1.4)};
    return r.render(spec, {cubeVolume(2, [](const glm::dvec3& p) { return p.x + 0.5 * p.y; })}, {}).image;
  }

  fs::path folder_;
};

TEST_F(PipelineCacheFile, AMissingFileIsWrittenAndAcceptedByTheNextRun) {
  const gpu::Context ctx;
  fs::path file;
  {
    gpu::PipelineCache first(ctx, folder_ / "vkvr");
    EXPECT_EQ(first.rejected(), "no file");
    first.save();
    file = first.file();
  }
  ASSERT_TRUE(fs::exists(file));
  const std::string bytes = readFile(file);
  ASSERT_GE(bytes.size(), 24u + 32u);  // the prefix and at least the Vulkan header
  EXPECT_EQ(bytes, cacheFile(bytes.substr(24)));  // the format as documented
  gpu::PipelineCache second(ctx, folder_ / "vkvr");
  EXPECT_EQ(second.rejected(), "");
  EXPECT_EQ(second.file(), file);
}

TEST_F(PipelineCacheFile, BadFilesAreIgnoredAndReplaced) {
  const ImageRGBA reference = render();  // writes a valid file
  const gpu::Context ctx;
  const fs::path file = gpu::PipelineCache(ctx, folder_ / "vkvr").file();
  const std::string valid = readFile(file);
  ASSERT_EQ(valid, cacheFile(valid.substr(24)));
  std::string otherVendor = valid.substr(24), otherUuid = otherVendor, corrupt = valid;
  otherVendor[8] ^= 0x5a;  // VkPipelineCacheHeaderVersionOne::vendorID
  otherUuid[16] ^= 0x01;   // its pipelineCacheUUID
  corrupt.back() ^= 0x40;  // a byte of the data, the checksum unchanged
  const std::pair<std::string, std::string> cases[] = {
      {"not a cache", "hello, I am not a pipeline cache"},
      {"empty", ""},
      {"truncated", valid.substr(0, valid.size() - 5)},
      {"corrupt", corrupt},
      {"another vendor", cacheFile(otherVendor)},
      {"another driver build", cacheFile(otherUuid)},
      {"no Vulkan header", cacheFile("tiny")},
  };
  const std::pair<std::string, std::string> expected[] = {
      {"not a cache", "not a vkvr pipeline cache"},
      {"empty", "not a vkvr pipeline cache"},
      {"truncated", "truncated or corrupt (size or checksum disagrees)"},
      {"corrupt", "truncated or corrupt (size or checksum disagrees)"},
      {"another vendor", "written for another device or driver"},
      {"another driver build", "written for another device or driver"},
      {"no Vulkan header", "no Vulkan pipeline-cache header"},
  };
  for (size_t i = 0; i < std::size(cases); ++i) {
    SCOPED_TRACE(cases[i].first);
    writeFile(file, cases[i].second);
    EXPECT_EQ(gpu::PipelineCache(ctx, folder_ / "vkvr").rejected(), expected[i].second);
    const ImageRGBA image = render();
    EXPECT_EQ(image.rgba, reference.rgba);
    EXPECT_EQ(gpu::PipelineCache(ctx, folder_ / "vkvr").rejected(), "") << "the bad file was not replaced";
  }
}

// Where the renderer keeps it by default: the XDG cache folder.
TEST(PipelineCacheFolder, IsTheXdgCacheFolder) {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) EXPECT_EQ(gpu::defaultPipelineCacheFolder(), fs::path(xdg) / "vkvr");
  else if (home && *home) EXPECT_EQ(gpu::defaultPipelineCacheFolder(), fs::path(home) / ".cache/vkvr");
  else EXPECT_TRUE(gpu::defaultPipelineCacheFolder().empty());
}

TEST_F(PipelineCacheFile, AnUnwritableFolderOnlySkipsTheSave) {
  writeFile(folder_, "a file where the cache folder would be");
  const ImageRGBA image = render();
  EXPECT_EQ(image.width, 24);
  EXPECT_FALSE(fs::is_directory(folder_));
  fs::remove(folder_);
}

}  // namespace
}  // namespace vkvr::test
