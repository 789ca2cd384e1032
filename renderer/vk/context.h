// A headless Vulkan context (no window, no surface): instance, one physical
// device with a graphics+compute queue, its logical device and a command
// pool. Every object is a vk::raii handle. In debug builds the Khronos
// validation layer is enabled when it is installed.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace vkvr::gpu {

struct DeviceInfo {
  int index = 0;
  std::string name;
  std::string type;    // "cpu", "discrete-gpu", ...
  std::string api;     // "1.3.230"
  std::string driver;  // driver name and info
  bool usable = false; // Vulkan 1.2+ with a graphics+compute queue
};

// Every physical device the loader reports. Throws InputError naming
// the packages to install when no Vulkan driver is present.
std::vector<DeviceInfo> listDevices();

class Context {
 public:
  // device: "" = the first usable device (GPUs before CPUs), a number = that
  // index of listDevices(), otherwise a case-insensitive substring of the name.
  // Throws InputError for a selector matching no usable device and when no
  // Vulkan device exists (naming the package to install).
  explicit Context(const std::string& device = "");

  const DeviceInfo& info() const { return info_; }
  const vk::raii::PhysicalDevice& physicalDevice() const { return physical_; }
  // The device's limits, queried once (a renderer consults them every frame).
  const vk::PhysicalDeviceLimits& limits() const { return limits_; }
  const vk::raii::Device& device() const { return device_; }
  const vk::raii::Queue& queue() const { return queue_; }
  const vk::raii::CommandPool& commandPool() const { return pool_; }
  uint32_t queueFamily() const { return family_; }
  bool validation() const { return validation_; }
  // Wall time the constructor took to make the instance (loader and driver
  // loaded) and to pick and open the device.
  double instanceMs() const { return instanceMs_; }
  double deviceMs() const { return deviceMs_; }

  // A memory type among typeBits with all of props: memoryType throws if none.
  std::optional<uint32_t> findMemoryType(uint32_t typeBits, vk::MemoryPropertyFlags props) const;
  uint32_t memoryType(uint32_t typeBits, vk::MemoryPropertyFlags props) const;

  // Records with `record`, submits, waits for completion.
  template <class F>
  void submitAndWait(F&& record) const {
    vk::raii::CommandBuffers cbs(device_, {*pool_, vk::CommandBufferLevel::ePrimary, 1});
    cbs[0].begin({vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record(cbs[0]);
    cbs[0].end();
    vk::raii::Fence fence(device_, vk::FenceCreateInfo{});
    const vk::CommandBuffer cb = *cbs[0];
    queue_.submit(vk::SubmitInfo{{}, {}, cb}, *fence);
    while (device_.waitForFences({*fence}, VK_TRUE, UINT64_MAX) == vk::Result::eTimeout) {
    }
  }

 private:
  vk::raii::Context context_;
  bool validation_ = false;
  double instanceMs_ = 0, deviceMs_ = 0;
  vk::raii::Instance instance_{nullptr};
  vk::raii::PhysicalDevice physical_{nullptr};
  DeviceInfo info_;
  vk::PhysicalDeviceLimits limits_;
  uint32_t family_ = 0;
  vk::raii::Device device_{nullptr};
  vk::raii::Queue queue_{nullptr};
  vk::raii::CommandPool pool_{nullptr};
};

// Memory the host maps and sees the device's writes in without flushes.
inline constexpr vk::MemoryPropertyFlags kHostMemory =
    vk::MemoryPropertyFlagBits::eHostVisible | vk::MemoryPropertyFlagBits::eHostCoherent;

// A buffer with its own host-visible (kHostMemory) or device-local memory.
struct Buffer {
  vk::raii::Buffer buffer{nullptr};
  vk::raii::DeviceMemory memory{nullptr};
  vk::DeviceSize size = 0;
  void* mapped = nullptr;  // host-visible buffers stay mapped

  Buffer() = default;
  Buffer(const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, bool hostVisible);
  template <class T>
  T* data() const { return static_cast<T*>(mapped); }
};

// An image with its own device-local memory and a view of all of it (one
// mip level, one layer) as viewType and aspect.
struct Image {
  vk::raii::Image image{nullptr};
  vk::raii::DeviceMemory memory{nullptr};
  vk::raii::ImageView view{nullptr};
  vk::DeviceSize size = 0;  // of the memory

  Image() = default;
  Image(const Context& ctx, const vk::ImageCreateInfo& info, vk::ImageViewType viewType, vk::ImageAspectFlags aspect);
};

// b, replaced by a new buffer when smaller than size: renderers keep their
// buffers from frame to frame, so a frame writes into pages already mapped
// (fresh ones cost a fault and zeroing each). A buffer serves one role, so
// its usage and memory never change.
Buffer& ensureSize(Buffer& b, const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, bool hostVisible);

vk::raii::ShaderModule shaderModule(const Context& ctx, std::span<const uint32_t> spirv);

}  // namespace vkvr::gpu
