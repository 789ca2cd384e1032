#include "vk/framebuffer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/packing.hpp>

namespace vkvr::gpu {
namespace {

size_t texelBytes(vk::Format f) {
  switch (f) {
    case vk::Format::eR32G32B32A32Sfloat: return 16;
    case vk::Format::eR16G16B16A16Sfloat: return 8;
    case vk::Format::eR8G8B8A8Unorm: return 4;
    default: throw std::logic_error("framebuffer format " + vk::to_string(f) + " is not one the host reads");
  }
}

void writeTexel(vk::Format f, void* dst, const glm::vec4& c) {
  if (f == vk::Format::eR32G32B32A32Sfloat) std::memcpy(dst, &c, 16);
  else if (f == vk::Format::eR16G16B16A16Sfloat) {
    const uint16_t h[4] = {glm::packHalf1x16(c.r), glm::packHalf1x16(c.g), glm::packHalf1x16(c.b), glm::packHalf1x16(c.a)};
    std::memcpy(dst, h, 8);
  } else {
    uint8_t b[4];
    for (int k = 0; k < 4; ++k) b[k] = uint8_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f));
    std::memcpy(dst, b, 4);
  }
}

glm::vec4 readTexel(vk::Format f, const void* src) {
  glm::vec4 c;
  if (f == vk::Format::eR32G32B32A32Sfloat) std::memcpy(&c, src, 16);
  else if (f == vk::Format::eR16G16B16A16Sfloat) {
    uint16_t h[4];
    std::memcpy(h, src, 8);
    for (int k = 0; k < 4; ++k) c[k] = glm::unpackHalf1x16(h[k]);
  } else {
    uint8_t b[4];
    std::memcpy(b, src, 4);
    for (int k = 0; k < 4; ++k) c[k] = b[k] / 255.0f;
  }
  return c;
}

const vk::ImageSubresourceRange kColorRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1);

}  // namespace

Framebuffer::Framebuffer(const Context& ctx, const Camera& camera, vk::Format format, vk::ImageUsageFlags usage,
                         vk::FormatFeatureFlags feature, FramebufferAccess access, Buffer& staging)
    : format_(format),
      width_(camera.width()),
      height_(camera.height()),
      bottomLeft_(camera.bottomLeftOrigin()),
      texel_(texelBytes(format)) {
  const vk::raii::Device& dev = ctx.device();
  const auto properties = ctx.physicalDevice().getFormatProperties(format);
  if ((properties.optimalTilingFeatures & feature) != feature)
    throw std::runtime_error("the Vulkan device lacks " + vk::to_string(feature) + " for " + vk::to_string(format));
  const auto makeImage = [&](bool linear) {
    return vk::raii::Image(
        dev, vk::ImageCreateInfo({}, vk::ImageType::e2D, format, vk::Extent3D(uint32_t(width_), uint32_t(height_), 1), 1, 1,
                                 vk::SampleCountFlagBits::e1, linear ? vk::ImageTiling::eLinear : vk::ImageTiling::eOptimal,
                                 usage | vk::ImageUsageFlagBits::eTransferSrc | vk::ImageUsageFlagBits::eTransferDst,
                                 vk::SharingMode::eExclusive, {},
                                 linear ? vk::ImageLayout::ePreinitialized : vk::ImageLayout::eUndefined));
  };
  direct_ = access == FramebufferAccess::Auto && (properties.linearTilingFeatures & feature) == feature;
  image_ = makeImage(direct_);
  if (direct_ && !ctx.findMemoryType(image_.getMemoryRequirements().memoryTypeBits, kHostMemory))
    image_ = makeImage(direct_ = false);
  const auto req = image_.getMemoryRequirements();
  memory_ = vk::raii::DeviceMemory(
      dev, {req.size, ctx.memoryType(req.memoryTypeBits, direct_ ? kHostMemory : vk::MemoryPropertyFlagBits::eDeviceLocal)});
  image_.bindMemory(*memory_, 0);
  view_ = vk::raii::ImageView(dev, vk::ImageViewCreateInfo({}, *image_, vk::ImageViewType::e2D, format, {}, kColorRange));
  bytes_ = req.size;
  if (direct_) {
    base_ = static_cast<char*>(memory_.mapMemory(0, VK_WHOLE_SIZE));
    layout_ = image_.getSubresourceLayout({vk::ImageAspectFlagBits::eColor, 0, 0});
  } else {
    staging_ = &ensureSize(staging, ctx, texel_ * size_t(width_) * size_t(height_),
                           vk::BufferUsageFlagBits::eTransferSrc | vk::BufferUsageFlagBits::eTransferDst, true);
    base_ = static_cast<char*>(staging_->mapped);
    layout_ = vk::SubresourceLayout(0, 0, texel_ * size_t(width_));
    bytes_ += staging_->size;
  }
}

char* Framebuffer::texelAt(int x, int y) const {
  return base_ + layout_.offset + size_t(y) * layout_.rowPitch + texel_ * size_t(x);
}

void Framebuffer::writeBackground(const BackgroundSpec& background) {
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      writeTexel(format_, texelAt(x, y), glm::vec4(glm::vec3(backgroundColor(background, x, storedRow(y))), 1.0f));
}

void Framebuffer::recordUpload(const vk::raii::CommandBuffer& cb, vk::ImageLayout layout, vk::PipelineStageFlags stage,
                               vk::AccessFlags access) const {
  if (direct_) {
    const vk::ImageMemoryBarrier toUse(vk::AccessFlagBits::eHostWrite, access, vk::ImageLayout::ePreinitialized, layout,
                                       VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *image_, kColorRange);
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eHost, stage, {}, {}, {}, toUse);
    return;
  }
  const vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                                   vk::Extent3D(uint32_t(width_), uint32_t(height_), 1));
  const vk::ImageMemoryBarrier toDst({}, vk::AccessFlagBits::eTransferWrite, vk::ImageLayout::eUndefined,
                                     vk::ImageLayout::eTransferDstOptimal, VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED,
                                     *image_, kColorRange);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eTopOfPipe, vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, toDst);
  cb.copyBufferToImage(*staging_->buffer, *image_, vk::ImageLayout::eTransferDstOptimal, region);
  const vk::ImageMemoryBarrier toUse(vk::AccessFlagBits::eTransferWrite, access, vk::ImageLayout::eTransferDstOptimal, layout,
                                     VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *image_, kColorRange);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, stage, {}, {}, {}, toUse);
}

void Framebuffer::recordDownload(const vk::raii::CommandBuffer& cb, vk::ImageLayout layout, vk::PipelineStageFlags stage,
                                 vk::AccessFlags access) const {
  if (direct_) {
    // The host reads a linear image in the general layout.
    const vk::ImageMemoryBarrier toHost(access, vk::AccessFlagBits::eHostRead, layout, vk::ImageLayout::eGeneral,
                                        VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *image_, kColorRange);
    cb.pipelineBarrier(stage, vk::PipelineStageFlagBits::eHost, {}, {}, {}, toHost);
    return;
  }
  const vk::BufferImageCopy region(0, 0, 0, {vk::ImageAspectFlagBits::eColor, 0, 0, 1}, {0, 0, 0},
                                   vk::Extent3D(uint32_t(width_), uint32_t(height_), 1));
  const vk::ImageMemoryBarrier toSrc(access, vk::AccessFlagBits::eTransferRead, layout, vk::ImageLayout::eTransferSrcOptimal,
                                     VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *image_, kColorRange);
  cb.pipelineBarrier(stage, vk::PipelineStageFlagBits::eTransfer, {}, {}, {}, toSrc);
  cb.copyImageToBuffer(*image_, vk::ImageLayout::eTransferSrcOptimal, *staging_->buffer, region);
  const vk::MemoryBarrier toHost(vk::AccessFlagBits::eTransferWrite, vk::AccessFlagBits::eHostRead);
  cb.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, toHost, {}, {});
}

ImageRGBA Framebuffer::readBack() const {
  ImageRGBA image(width_, height_);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x) {
      const glm::vec4 c = readTexel(format_, texelAt(x, y));
      float* out = image.at(x, storedRow(y));
      out[0] = c.r;
      out[1] = c.g;
      out[2] = c.b;
      out[3] = 1.0f - c.a;
    }
  return image;
}

}  // namespace vkvr::gpu
