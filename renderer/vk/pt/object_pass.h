// The spec's objects in the projected-tetrahedra renderer (docs/pt.md,
// "Objects"). Before the tets, the opaque meshes are rasterized
// (shaders/opaque_mesh.*) into the framebuffer, lit as the exact integrator
// lights them, with transmittance 0, and into an image of the nearest hit's
// ray parameter per pixel (a depth test on the depth along the view picks
// it). The tets' fragments (pt.frag with VKVR_OBJECTS, pt_objects.glsl) read
// that image: exact (the default) ends each segment at the hit, so the light
// composited over the surface is the volume's in front of it, as the exact
// integrator's; objects=depth_test drops a fragment whose segment starts
// behind the hit and keeps the others whole (VTK's choice). Isosurfaces of
// the projected field are crossed in the fragments: the field is linear in a
// tet, so the crossing and its normal are exact, and a semi-transparent one
// composites there with its opacity.
#pragma once

#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan_raii.hpp>

#include "camera/camera.h"
#include "mesh/objects.h"
#include "vk/context.h"
#include "vk/pt/approximations.h"

namespace vkvr::pt {

// InputError, naming the key, for what the renderer cannot draw exactly:
// objects under interp=screen or integration=gouraud (no per-fragment
// segment), isosurfaces under tf=pre, of a field it does not project, or more
// than kMaxIsosurfaces of them.
void checkObjects(const Spec& spec, const SceneObjects& objects, const std::vector<Volume>& volumes,
                  const Approximations& a);
constexpr size_t kMaxIsosurfaces = 4;  // pt_objects.glsl's

// Set 1 of the pipelines with objects (pt_objects.glsl, pt.vert): the hit
// image, the isosurface table, the tets' isosurface texels.
vk::raii::DescriptorSetLayout objectSetLayout(const vk::raii::Device& dev);

// Whether the objects need the lighting table (an object is lit).
bool objectsLit(const SceneObjects& objects);

// The opaque-mesh pipeline for one framebuffer format, kept from frame to frame.
struct OpaqueMeshPipeline {
  OpaqueMeshPipeline(const gpu::Context& ctx, const vk::raii::PipelineCache& cache, vk::Format format);
  vk::Format format;
  vk::raii::RenderPass renderPass{nullptr};
  vk::raii::DescriptorSetLayout setLayout{nullptr};  // the lighting table
  vk::raii::PipelineLayout layout{nullptr};
  vk::raii::Pipeline pipeline{nullptr};
};

// One frame's objects: the meshes' vertices, the hit image, the descriptor sets.
class ObjectPass {
 public:
  // volumes: the projected ones (merged in this order); lighting: the frame's
  // lighting table (shaders/shading.glsl); colour: the framebuffer's view.
  ObjectPass(const gpu::Context& ctx, const OpaqueMeshPipeline& pipeline, vk::DescriptorSetLayout ptSetLayout,
             const Camera& camera, const SceneObjects& objects, const std::vector<Volume>& volumes,
             const gpu::Buffer& lighting, const vk::raii::ImageView& colour);
  // Draws the meshes (colour from ColorAttachmentOptimal to the same) and
  // makes the hit image readable by the tets' fragments.
  void record(const vk::raii::CommandBuffer& cb) const;
  vk::DescriptorSet ptSet() const { return *sets_[1]; }
  vk::DeviceSize bytes() const { return bytes_; }

 private:
  gpu::Image makeImage(const gpu::Context& ctx, vk::Format format, vk::ImageUsageFlags usage, vk::ImageAspectFlags aspect);

  const OpaqueMeshPipeline& pipeline_;
  uint32_t width_, height_, vertices_ = 0;
  glm::vec4 push_[2];  // opaque_mesh.frag's OpaqueCamera
  gpu::Buffer vertexBuf_, isoTableBuf_, tetIsoBuf_;
  gpu::Image hit_, depth_;
  vk::raii::BufferView isoTableView_{nullptr}, tetIsoView_{nullptr}, lightingView_{nullptr};
  vk::raii::Framebuffer framebuffer_{nullptr};
  vk::raii::DescriptorPool pool_{nullptr};
  vk::raii::DescriptorSets sets_{nullptr};  // 0: the opaque pipeline's, 1: the tets' set 1
  vk::DeviceSize bytes_ = 0;
};

}  // namespace vkvr::pt
