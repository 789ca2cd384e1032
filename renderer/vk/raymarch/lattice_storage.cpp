#include "vk/raymarch/lattice_storage.h"

#include <cmath>
#include <cstring>

#include "util/parallel.h"

namespace vkvr::raymarch {
namespace {

size_t texelBytes(VolumeFormat f) { return f == VolumeFormat::R32f ? 4 : f == VolumeFormat::R16 ? 2 : 1; }

// A 64-bit fingerprint of what the copy holds, to keep it between frames.
uint64_t fingerprint(const Volume& v, VolumeFormat f, bool inBuffer) {
  uint64_t h = 1469598103934665603ull ^ (uint64_t(f) << 1 | uint64_t(inBuffer));
  const auto mix = [&h](uint64_t x) { h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2); };
  for (int d : v.lattice->dims) mix(uint64_t(d));
  uint64_t bits;
  for (double s : v.scalar) std::memcpy(&bits, &s, 8), mix(bits);
  return h;
}

const vk::ImageSubresourceRange kWhole(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);

}  // namespace

vk::Format formatOf(VolumeFormat f) {
  switch (f) {
    case VolumeFormat::R32f: return vk::Format::eR32Sfloat;
    case VolumeFormat::R16: return vk::Format::eR16Unorm;
    case VolumeFormat::R8: return vk::Format::eR8Unorm;
  }
  return vk::Format::eR32Sfloat;
}
const char* nameOf(VolumeFormat f) { return f == VolumeFormat::R32f ? "r32f" : f == VolumeFormat::R16 ? "r16" : "r8"; }

LatticeStorage::LatticeStorage(const gpu::Context& ctx) : ctx_(ctx) {
  placeholder_ = makeImage(vk::Format::eR32Sfloat, {1, 1, 1});
  ctx_.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eTopOfPipe, vk::PipelineStageFlagBits::eComputeShader, {}, {}, {},
                       vk::ImageMemoryBarrier({}, vk::AccessFlagBits::eShaderRead, vk::ImageLayout::eUndefined,
                                              vk::ImageLayout::eShaderReadOnlyOptimal, VK_QUEUE_FAMILY_IGNORED,
                                              VK_QUEUE_FAMILY_IGNORED, *placeholder_.image, kWhole));
  });
  placeholderBuffer_ = gpu::Buffer(ctx_, 16, vk::BufferUsageFlagBits::eUniformTexelBuffer, true);
  std::memset(placeholderBuffer_.mapped, 0, 16);
  placeholderView_ = vk::raii::BufferView(ctx_.device(), vk::BufferViewCreateInfo({}, *placeholderBuffer_.buffer,
                                                                                  vk::Format::eR32Sfloat, 0, VK_WHOLE_SIZE));
}

LatticeStorage::Image LatticeStorage::makeImage(vk::Format format, const std::array<int, 3>& dims) const {
  return Image(ctx_,
               vk::ImageCreateInfo({}, vk::ImageType::e3D, format,
                                   vk::Extent3D(uint32_t(dims[0]), uint32_t(dims[1]), uint32_t(dims[2])), 1, 1,
                                   vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal,
                                   vk::ImageUsageFlagBits::eSampled | vk::ImageUsageFlagBits::eTransferDst),
               vk::ImageViewType::e3D, vk::ImageAspectFlagBits::eColor);
}

bool LatticeStorage::fitsBuffer(const Volume& volume, VolumeFormat format) const {
  const auto features = ctx_.physicalDevice().getFormatProperties(formatOf(format)).bufferFeatures;
  return uint64_t(volume.lattice->pointCount()) <= ctx_.limits().maxTexelBufferElements &&
         bool(features & vk::FormatFeatureFlagBits::eUniformTexelBuffer);
}

bool LatticeStorage::update(const Volume& volume, VolumeFormat format, bool inBuffer, double sMin, double sMax) {
  const uint64_t key = fingerprint(volume, format, inBuffer);
  if (key == key_ && (*image_.view || *bufferView_)) return false;
  image_ = Image{};
  bufferView_ = nullptr;
  buffer_ = gpu::Buffer();
  key_ = 0;

  // The stored values: the scalar (r32f), or its place in the data's range (r16, r8).
  const size_t count = volume.scalar.size(), bytes = count * texelBytes(format);
  gpu::Buffer& staging = gpu::ensureSize(staging_, ctx_, bytes, vk::BufferUsageFlagBits::eTransferSrc, true);
  char* out = static_cast<char*>(staging.mapped);
  const double range = sMax > sMin ? sMax - sMin : 0.0;
  parallelRanges(uint32_t(count), [&](uint32_t begin, uint32_t end) {
    for (uint32_t i = begin; i < end; ++i) {
      const double s = volume.scalar[i];
      if (format == VolumeFormat::R32f) {
        const float v = float(s);
        std::memcpy(out + 4 * size_t(i), &v, 4);
        continue;
      }
      const double unit = range > 0 ? (s - sMin) / range : 0.0;
      if (format == VolumeFormat::R16) {
        const uint16_t q = uint16_t(std::lround(unit * 65535.0));
        std::memcpy(out + 2 * size_t(i), &q, 2);
      } else {
        out[i] = char(uint8_t(std::lround(unit * 255.0)));
      }
    }
  });

  const std::array<int, 3>& dims = volume.lattice->dims;
  if (inBuffer) {
    buffer_ = gpu::Buffer(ctx_, bytes, vk::BufferUsageFlagBits::eUniformTexelBuffer | vk::BufferUsageFlagBits::eTransferDst, false);
    bufferView_ = vk::raii::BufferView(ctx_.device(), vk::BufferViewCreateInfo({}, *buffer_.buffer, formatOf(format), 0, VK_WHOLE_SIZE));
    ctx_.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
      cb.copyBuffer(*staging.buffer, *buffer_.buffer, vk::BufferCopy(0, 0, bytes));
      const vk::MemoryBarrier copied(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead);
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, copied, {}, {});
    });
    bytes_ = buffer_.size;
  } else {
    image_ = makeImage(formatOf(format), dims);
    const vk::Extent3D extent{uint32_t(dims[0]), uint32_t(dims[1]), uint32_t(dims[2])};
    ctx_.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eTopOfPipe, vk::PipelineStageFlagBits::eTransfer, {}, {}, {},
                         vk::ImageMemoryBarrier({}, vk::AccessFlagBits::eTransferWrite, vk::ImageLayout::eUndefined,
                                                vk::ImageLayout::eTransferDstOptimal, VK_QUEUE_FAMILY_IGNORED,
                                                VK_QUEUE_FAMILY_IGNORED, *image_.image, kWhole));
      cb.copyBufferToImage(*staging.buffer, *image_.image, vk::ImageLayout::eTransferDstOptimal,
                           vk::BufferImageCopy(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0}, extent));
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, {}, {},
                         vk::ImageMemoryBarrier(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eShaderRead,
                                                vk::ImageLayout::eTransferDstOptimal, vk::ImageLayout::eShaderReadOnlyOptimal,
                                                VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *image_.image, kWhole));
    });
    bytes_ = image_.image.getMemoryRequirements().size;
  }
  key_ = key;
  return true;
}

}  // namespace vkvr::raymarch
