// The picture a Vulkan renderer draws, as the host writes and reads it: a 2-D
// colour image whose texels hold (light reaching the eye, transmittance). The
// background goes in first, per pixel (transmittance 1); the renderer
// composites over it; read-back gives the ImageRGBA the spec asks for
// (A = 1 - transmittance, rows as image.origin says), as the exact integrator
// writes it. Shared by the projected-tetrahedra renderer (a colour attachment
// it blends into) and the ray marcher (a storage image it reads and writes).
#pragma once

#include <vulkan/vulkan_raii.hpp>

#include "camera/camera.h"
#include "image/image.h"
#include "spec/spec.h"
#include "vk/context.h"
#include "vk/framebuffer_access.h"

namespace vkvr::gpu {

class Framebuffer {
 public:
  // format: R32G32B32A32Sfloat, R16G16B16A16Sfloat or R8G8B8A8Unorm. usage:
  // what the renderer does with the image (transfer use is added); feature:
  // the format feature that use needs, which decides whether the linear image
  // will do. staging: the renderer's buffer for the staged path, kept from
  // frame to frame and replaced only by a larger one.
  Framebuffer(const Context& ctx, const Camera& camera, vk::Format format, vk::ImageUsageFlags usage,
              vk::FormatFeatureFlags feature, FramebufferAccess access, Buffer& staging);

  // The background behind every pixel, transmittance 1 (before recordUpload).
  void writeBackground(const BackgroundSpec& background);
  // Records what brings the host's texels into the image, ending in `layout`
  // for the renderer's first use (stage, access).
  void recordUpload(const vk::raii::CommandBuffer& cb, vk::ImageLayout layout, vk::PipelineStageFlags stage,
                    vk::AccessFlags access) const;
  // Records what makes the renderer's last writes (from `layout`, after
  // stage/access) visible to the host.
  void recordDownload(const vk::raii::CommandBuffer& cb, vk::ImageLayout layout, vk::PipelineStageFlags stage,
                      vk::AccessFlags access) const;
  // The picture, after the submission that recorded the download completed.
  ImageRGBA readBack() const;

  const vk::raii::Image& image() const { return image_; }
  const vk::raii::ImageView& view() const { return view_; }
  bool direct() const { return direct_; }
  vk::DeviceSize bytes() const { return bytes_; }  // the image and the staging buffer it uses

 private:
  char* texelAt(int x, int y) const;
  int storedRow(int y) const { return bottomLeft_ ? height_ - 1 - y : y; }

  vk::Format format_;
  int width_, height_;
  bool bottomLeft_;
  bool direct_ = false;
  size_t texel_;
  vk::raii::Image image_{nullptr};
  vk::raii::DeviceMemory memory_{nullptr};
  vk::raii::ImageView view_{nullptr};
  const Buffer* staging_ = nullptr;
  char* base_ = nullptr;  // where texel (0, 0) lies in host memory
  vk::SubresourceLayout layout_;
  vk::DeviceSize bytes_ = 0;
};

}  // namespace vkvr::gpu
