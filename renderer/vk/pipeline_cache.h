// A VkPipelineCache kept on disk between processes, so that a driver that
// fills it does not compile the same pipelines again in the next vkvr run.
// (GPU drivers fill it; Mesa 22's lavapipe stores only the 32-byte header, so
// on it this saves nothing: docs/pt.md, "Start-up".) The file lives in the XDG
// cache folder, named after the device and driver (vendor, device, driver
// version, pipelineCacheUUID) and a hash of vkvr's SPIR-V, so another GPU,
// driver or vkvr build never reads it. A file that is unreadable, truncated,
// corrupt (its checksum disagrees) or written for another device is not given
// to the driver but ignored, and replaced at the next save: the cache can only
// save time, never fail a render.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace vkvr::gpu {

class Context;

// $XDG_CACHE_HOME/vkvr, else $HOME/.cache/vkvr; empty when neither is set.
std::filesystem::path defaultPipelineCacheFolder();

class PipelineCache {
 public:
  // Reads folder's file for this device and build, if there is a valid one
  // (no folder: an empty cache, never saved).
  PipelineCache(const Context& ctx, const std::filesystem::path& folder);

  const vk::raii::PipelineCache& cache() const { return cache_; }
  const std::filesystem::path& file() const { return file_; }
  // Why the file's data was not used ("" when it was).
  const std::string& rejected() const { return rejected_; }
  // The driver data the file holds (after save(): what the driver gave).
  size_t storedBytes() const { return stored_.size(); }

  // Writes the driver's current data (atomically) when it differs from what
  // the file holds. Best effort: a folder that cannot be written is skipped.
  void save();

 private:
  std::vector<char> accepted(const std::vector<char>& bytes, const vk::PhysicalDeviceProperties& props);

  vk::raii::PipelineCache cache_{nullptr};
  std::filesystem::path file_;
  std::vector<char> stored_;  // the driver data the file holds
  std::string rejected_;
};

}  // namespace vkvr::gpu
