// The lattice's scalar on the device, in the ray marcher's chosen precision
// (volume=r32f|r16|r8: float, or 16/8-bit normalised over the data's range,
// decoded as s = decode.x + decode.y * stored). Held as a 3-D image, which the
// sampler's linear filter needs (filter=hardware), or as a uniform texel
// buffer, which the shader fetches by hand (trilinear, nearest, step=cells):
// lavapipe fetches a texel buffer's element faster than an image's (a 200^3
// march ~17 % faster). The other binding gets a one-texel placeholder. Kept
// from frame to frame while the data, precision and holder are the same.
#pragma once

#include <array>
#include <cstdint>

#include <glm/glm.hpp>
#include <vulkan/vulkan_raii.hpp>

#include "mesh/tet_mesh.h"
#include "vk/context.h"
#include "vk/raymarch/approximations.h"

namespace vkvr::raymarch {

vk::Format formatOf(VolumeFormat f);
const char* nameOf(VolumeFormat f);

class LatticeStorage {
 public:
  explicit LatticeStorage(const gpu::Context& ctx);

  // Whether the device takes the lattice as a texel buffer of this format
  // (its size within maxTexelBufferElements, the format supported).
  bool fitsBuffer(const Volume& volume, VolumeFormat format) const;

  // Makes the device copy of the volume's scalar (sMin..sMax its range) in
  // `format`, as a texel buffer or an image; returns false when the last
  // frame's copy serves.
  bool update(const Volume& volume, VolumeFormat format, bool inBuffer, double sMin, double sMax);

  const vk::raii::ImageView& imageView() const { return *image_.view ? image_.view : placeholder_.view; }
  vk::BufferView bufferView() const { return *bufferView_ ? *bufferView_ : *placeholderView_; }
  vk::DeviceSize bytes() const { return bytes_; }

 private:
  using Image = gpu::Image;
  Image makeImage(vk::Format format, const std::array<int, 3>& dims) const;

  const gpu::Context& ctx_;
  uint64_t key_ = 0;
  Image image_, placeholder_;
  gpu::Buffer buffer_, placeholderBuffer_, staging_;
  vk::raii::BufferView bufferView_{nullptr}, placeholderView_{nullptr};
  vk::DeviceSize bytes_ = 0;
};

}  // namespace vkvr::raymarch
