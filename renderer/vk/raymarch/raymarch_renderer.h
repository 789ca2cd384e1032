// The Vulkan ray marcher for regular and rectilinear grids (headless; a
// compute shader, shaders/raymarch.comp). Named stages: upload (the lattice's
// scalar into a 3-D image in the chosen storage precision, kept for the next
// frame while the data are the same; the transfer function, the jitter tile,
// the pre-integration table), march (one invocation per pixel, front to back
// over the background), read-back (vk/framebuffer.h, as the PT renderer).
// step=cells integrates every cell exactly; the other settings are the
// sampling approximations of fixed-step marchers (docs/raymarch.md). With
// objects, the opaque meshes are drawn first (vk/object_pass.h) and each ray
// ends at its pixel's hit (surface_step).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "vk/framebuffer_access.h"
#include "vk/raymarch/approximations.h"

namespace vkvr {
struct SceneObjects;  // mesh/objects.h
}
namespace vkvr::gpu {
class Context;
struct OpaqueMeshPipeline;  // vk/object_pass.h
}

namespace vkvr::raymarch {

struct RaymarchStats {
  int64_t samples = 0;         // fixed steps: samples taken, over all rays
  int64_t samplesSkipped = 0;  // of those, in bricks where the table is zero: counted, not fetched
  int64_t cells = 0;           // step=cells: cell segments integrated
  int64_t rays = 0;            // pixels
  std::array<int, 3> lattice{0, 0, 0};
  double stepLength = 0;       // fixed steps: the step in world units
  double voxel = 0;            // the lattice's smallest cell edge in world units ("vox")
  double opacityUnit = 1;      // u of the opacity model: 1 / max extinction
  VolumeFormat volume = VolumeFormat::R32f;  // the 3-D image's precision, as used
  int transferPoints = 0;      // points of the transfer function the shader reads
  bool volumeUploaded = false; // false: the 3-D image of the previous frame served
  double uploadMs = 0, marchMs = 0, readbackMs = 0, setupMs = 0, totalMs = 0;
  uint64_t deviceBytes = 0;    // images and buffers the frame used
};

struct RaymarchResult {
  ImageRGBA image;
  RaymarchStats stats;
};

class RaymarchRenderer {
 public:
  // device: as gpu::Context ("" = first usable, an index, or a name substring).
  explicit RaymarchRenderer(const std::string& device = "", gpu::FramebufferAccess access = gpu::FramebufferAccess::Auto);
  ~RaymarchRenderer();

  // Renders the spec's one trilinear volume and its objects (loaded:
  // mesh/objects.h) with the given settings. Throws InputError for what this
  // renderer cannot draw, naming the spec key. Without objects: those of
  // spec.objects (loadObjects).
  RaymarchResult render(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                        const Approximations& settings);
  RaymarchResult render(const Spec& spec, const std::vector<Volume>& volumes, const Approximations& settings);

  std::string deviceName() const;
  const gpu::Context& context() const { return *context_; }

  // Fixed riemann steps skip bricks of the lattice where the table is zero
  // (on by default; the image and the samples counted are the same either
  // way). Off: for the tests that prove that, and for benchmarks.
  void setSkipEmptySpace(bool on) { skipEmptySpace_ = on; }

 private:
  std::unique_ptr<gpu::Context> context_;
  gpu::FramebufferAccess access_;
  bool skipEmptySpace_ = true;
  struct Pipeline;  // compiled once per distinct setting
  std::vector<std::unique_ptr<Pipeline>> pipelines_;
  struct Resources;  // samplers, the 3-D image and buffers kept from frame to frame
  std::unique_ptr<Resources> resources_;
  std::unique_ptr<gpu::OpaqueMeshPipeline> opaqueMesh_;  // for specs with objects
  const Pipeline& pipelineFor(const void* specConstants, size_t size);
};

// The transfer function as shaders/raymarch_tf.glsl reads it: (rgb, tau) per
// point, then per point (s, 1 / (s_next - s) or 0, 0, 0).
std::vector<glm::vec4> transferTexels(const TransferFunctionSpec& tf);

// The kRendererAttribute JSON: method raymarch, every setting, what they
// resolved to (step in world units, opacity unit, storage), device, version
// and the frame's counts.
std::string rendererAttribute(const Approximations& settings, const std::string& device, const std::string& version,
                              const RaymarchStats& stats);

}  // namespace vkvr::raymarch
