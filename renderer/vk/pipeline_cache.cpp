#include "vk/pipeline_cache.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>

#include "spirv.h"
#include "util/atomic_file.h"
#include "vk/context.h"

namespace vkvr::gpu {
namespace {

namespace fs = std::filesystem;

// The file: this magic, the driver data's size and FNV-1a hash (little-endian
// uint64 each), then the data as vkGetPipelineCacheData gave it.
constexpr char kMagic[8] = {'V', 'K', 'V', 'R', 'P', 'C', '0', '1'};
constexpr size_t kPrefix = sizeof kMagic + 2 * sizeof(uint64_t);

uint64_t fnv1a(const void* data, size_t size, uint64_t h = 14695981039346656037ull) {
  for (size_t i = 0; i < size; ++i) h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  return h;
}

uint64_t readU64(const char* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | static_cast<unsigned char>(p[i]);
  return v;
}
void appendU64(std::vector<char>& out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(char(v >> (8 * i)));
}

}  // namespace

std::filesystem::path defaultPipelineCacheFolder() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "vkvr";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "vkvr";
  return {};
}

PipelineCache::PipelineCache(const Context& ctx, const fs::path& folder) {
  const vk::PhysicalDeviceProperties props = ctx.physicalDevice().getProperties();
  if (!folder.empty()) {
    // Named after everything the data is valid for.
    uint64_t key = fnv1a(&props.vendorID, sizeof props.vendorID);
    key = fnv1a(&props.deviceID, sizeof props.deviceID, key);
    key = fnv1a(&props.driverVersion, sizeof props.driverVersion, key);
    key = fnv1a(props.pipelineCacheUUID.data(), VK_UUID_SIZE, key);
    key = fnv1a(spirv::kSha256, sizeof spirv::kSha256, key);
    char name[40];
    std::snprintf(name, sizeof name, "pipelines-%016llx.bin", static_cast<unsigned long long>(key));
    file_ = folder / name;
    std::ifstream in(file_, std::ios::binary);
    if (in) stored_ = accepted(std::vector<char>(std::istreambuf_iterator<char>(in), {}), props);
    else rejected_ = "no file";
  } else {
    rejected_ = "no cache folder";
  }
  cache_ = vk::raii::PipelineCache(ctx.device(), vk::PipelineCacheCreateInfo({}, stored_.size(), stored_.data()));
}

// The driver data in a file's bytes, or nothing (with the reason in rejected_).
std::vector<char> PipelineCache::accepted(const std::vector<char>& bytes, const vk::PhysicalDeviceProperties& props) {
  if (bytes.size() < kPrefix || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    rejected_ = "not a vkvr pipeline cache";
    return {};
  }
  const uint64_t size = readU64(bytes.data() + 8), hash = readU64(bytes.data() + 16);
  std::vector<char> data(bytes.begin() + kPrefix, bytes.end());
  if (data.size() != size || fnv1a(data.data(), data.size()) != hash) {
    rejected_ = "truncated or corrupt (size or checksum disagrees)";
    return {};
  }
  // VkPipelineCacheHeaderVersionOne: header size, version, vendor, device, UUID.
  uint32_t header[4];
  if (data.size() < sizeof header + VK_UUID_SIZE) {
    rejected_ = "no Vulkan pipeline-cache header";
    return {};
  }
  std::memcpy(header, data.data(), sizeof header);
  if (header[0] < sizeof header + VK_UUID_SIZE || header[0] > data.size() ||
      header[1] != uint32_t(vk::PipelineCacheHeaderVersion::eOne) || header[2] != props.vendorID ||
      header[3] != props.deviceID ||
      std::memcmp(data.data() + sizeof header, props.pipelineCacheUUID.data(), VK_UUID_SIZE) != 0) {
    rejected_ = "written for another device or driver";
    return {};
  }
  rejected_.clear();
  return data;
}

void PipelineCache::save() {
  if (file_.empty()) return;
  const std::vector<uint8_t> data = cache_.getData();
  if (data.size() == stored_.size() && std::memcmp(data.data(), stored_.data(), data.size()) == 0) return;
  std::vector<char> bytes(kMagic, kMagic + sizeof kMagic);
  appendU64(bytes, data.size());
  appendU64(bytes, fnv1a(data.data(), data.size()));
  bytes.insert(bytes.end(), data.begin(), data.end());
  try {
    fs::create_directories(file_.parent_path());
    writeAtomically(file_, [&](const fs::path& tmp) {
      std::ofstream out(tmp, std::ios::binary);
      out.write(bytes.data(), std::streamsize(bytes.size()));
      if (!out) throw std::runtime_error("cannot write " + tmp.string());
    });
    stored_.assign(data.begin(), data.end());
  } catch (const std::exception&) {
    // A cache that cannot be written only costs the next run its compile time.
  }
}

}  // namespace vkvr::gpu
