#include "vk/context.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <stdexcept>

#include "util/error.h"

namespace vkvr::gpu {
namespace {

const char* kNoDevice =
    "no Vulkan device found; install a Vulkan driver: on Debian/Ubuntu "
    "`apt-get install mesa-vulkan-drivers` (Mesa lavapipe, a CPU device) or your GPU's driver";

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

std::string versionString(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

std::string typeName(vk::PhysicalDeviceType t) {
  switch (t) {
    case vk::PhysicalDeviceType::eCpu: return "cpu";
    case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete-gpu";
    case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated-gpu";
    case vk::PhysicalDeviceType::eVirtualGpu: return "virtual-gpu";
    default: return "other";
  }
}

int graphicsComputeFamily(const vk::raii::PhysicalDevice& pd) {
  const auto families = pd.getQueueFamilyProperties();
  for (size_t i = 0; i < families.size(); ++i) {
    const auto f = families[i].queueFlags;
    if ((f & vk::QueueFlagBits::eGraphics) && (f & vk::QueueFlagBits::eCompute)) return int(i);
  }
  return -1;
}

bool validationAvailable(const vk::raii::Context& context) {
#ifdef NDEBUG
  (void)context;
  return false;
#else
  for (const auto& l : context.enumerateInstanceLayerProperties())
    if (std::string(l.layerName.data()) == "VK_LAYER_KHRONOS_validation") return true;
  return false;
#endif
}

vk::raii::Instance makeInstance(const vk::raii::Context& context, bool validation) {
  vk::ApplicationInfo app("vkvr", 1, "vkvr", 1, VK_API_VERSION_1_2);
  const char* layers[] = {"VK_LAYER_KHRONOS_validation"};
  vk::InstanceCreateInfo info({}, &app, validation ? 1u : 0u, layers, 0, nullptr);
  try {
    return vk::raii::Instance(context, info);
  } catch (const vk::SystemError& e) {
    throw InputError("", "Vulkan", std::string(kNoDevice) + " (vkCreateInstance: " + e.what() + ")");
  }
}

DeviceInfo describe(const vk::raii::PhysicalDevice& pd, int index) {
  const auto props = pd.getProperties();
  DeviceInfo d;
  d.index = index;
  d.name = props.deviceName.data();
  d.type = typeName(props.deviceType);
  d.api = versionString(props.apiVersion);
  vk::PhysicalDeviceDriverProperties driver;
  vk::PhysicalDeviceProperties2 p2;
  p2.pNext = &driver;
  (*pd).getProperties2(&p2);
  d.driver = std::string(driver.driverName.data()) + " " + driver.driverInfo.data();
  d.usable = props.apiVersion >= VK_API_VERSION_1_2 && graphicsComputeFamily(pd) >= 0;
  return d;
}

}  // namespace

std::vector<DeviceInfo> listDevices() {
  vk::raii::Context context;
  vk::raii::Instance instance = makeInstance(context, false);
  vk::raii::PhysicalDevices devices(instance);
  if (devices.empty()) throw InputError("", "Vulkan", kNoDevice);
  std::vector<DeviceInfo> out;
  for (size_t i = 0; i < devices.size(); ++i) out.push_back(describe(devices[i], int(i)));
  return out;
}

Context::Context(const std::string& selector) {
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); };
  const auto start = Clock::now();
  validation_ = validationAvailable(context_);
  instance_ = makeInstance(context_, validation_);
  instanceMs_ = ms(start);
  const auto deviceStart = Clock::now();
  vk::raii::PhysicalDevices devices(instance_);
  if (devices.empty()) throw InputError("", "Vulkan", kNoDevice);

  int chosen = -1;
  std::string names;
  for (size_t i = 0; i < devices.size(); ++i) {
    const DeviceInfo d = describe(devices[i], int(i));
    names += (names.empty() ? "" : ", ") + std::to_string(i) + ": " + d.name;
    if (!d.usable) continue;
    bool match;
    if (selector.empty()) match = true;
    else if (std::all_of(selector.begin(), selector.end(), ::isdigit)) match = std::stoi(selector) == int(i);
    else match = lower(d.name).find(lower(selector)) != std::string::npos;
    if (!match) continue;
    // With no selector, prefer a GPU over a CPU implementation.
    if (chosen < 0 || (selector.empty() && d.type != "cpu" && describe(devices[chosen], chosen).type == "cpu"))
      chosen = int(i);
  }
  if (chosen < 0)
    throw InputError("--device", selector.empty() ? "(any)" : selector,
                     "no usable Vulkan 1.2 device with a graphics+compute queue matches; devices: " + names);
  physical_ = std::move(devices[chosen]);
  info_ = describe(physical_, chosen);
  limits_ = physical_.getProperties().limits;
  family_ = uint32_t(graphicsComputeFamily(physical_));

  const float priority = 1.0f;
  vk::DeviceQueueCreateInfo queueInfo({}, family_, 1, &priority);
  vk::PhysicalDeviceFeatures features;
  features.fragmentStoresAndAtomics = VK_FALSE;
  vk::DeviceCreateInfo deviceInfo({}, queueInfo, {}, {}, &features);
  device_ = vk::raii::Device(physical_, deviceInfo);
  queue_ = vk::raii::Queue(device_, family_, 0);
  pool_ = vk::raii::CommandPool(device_, {vk::CommandPoolCreateFlagBits::eResetCommandBuffer, family_});
  deviceMs_ = ms(deviceStart);
}

std::optional<uint32_t> Context::findMemoryType(uint32_t typeBits, vk::MemoryPropertyFlags props) const {
  const auto mem = physical_.getMemoryProperties();
  for (uint32_t i = 0; i < mem.memoryTypeCount; ++i)
    if ((typeBits & (1u << i)) && (mem.memoryTypes[i].propertyFlags & props) == props) return i;
  return std::nullopt;
}

uint32_t Context::memoryType(uint32_t typeBits, vk::MemoryPropertyFlags props) const {
  if (const auto type = findMemoryType(typeBits, props)) return *type;
  throw std::runtime_error("no Vulkan memory type with the required properties");
}

Image::Image(const Context& ctx, const vk::ImageCreateInfo& info, vk::ImageViewType viewType, vk::ImageAspectFlags aspect) {
  const vk::raii::Device& dev = ctx.device();
  image = vk::raii::Image(dev, info);
  const auto req = image.getMemoryRequirements();
  memory = vk::raii::DeviceMemory(dev, {req.size, ctx.memoryType(req.memoryTypeBits, vk::MemoryPropertyFlagBits::eDeviceLocal)});
  image.bindMemory(*memory, 0);
  view = vk::raii::ImageView(dev, vk::ImageViewCreateInfo({}, *image, viewType, info.format, {}, {aspect, 0, 1, 0, 1}));
  size = req.size;
}

Buffer::Buffer(const Context& ctx, vk::DeviceSize sz, vk::BufferUsageFlags usage, bool hostVisible) : size(sz) {
  buffer = vk::raii::Buffer(ctx.device(), {{}, std::max<vk::DeviceSize>(sz, 16), usage});
  const auto req = buffer.getMemoryRequirements();
  const auto props = hostVisible ? kHostMemory : vk::MemoryPropertyFlags(vk::MemoryPropertyFlagBits::eDeviceLocal);
  memory = vk::raii::DeviceMemory(ctx.device(), {req.size, ctx.memoryType(req.memoryTypeBits, props)});
  buffer.bindMemory(*memory, 0);
  if (hostVisible) mapped = memory.mapMemory(0, VK_WHOLE_SIZE);
}

Buffer& ensureSize(Buffer& b, const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, bool hostVisible) {
  if (b.size < size) {
    b = Buffer();  // the old memory goes before the new is allocated
    b = Buffer(ctx, size, usage, hostVisible);
  }
  return b;
}

vk::raii::ShaderModule shaderModule(const Context& ctx, std::span<const uint32_t> spirv) {
  return vk::raii::ShaderModule(ctx.device(), {{}, spirv.size_bytes(), spirv.data()});
}

}  // namespace vkvr::gpu
