// The spec's opaque objects in the Vulkan renderers (docs/pt.md and
// docs/raymarch.md, "Objects"). Before the volume, the opaque meshes are
// drawn (shaders/opaque_mesh.*; coverage and hit by the exact integrator's
// ray-triangle test in the fragment) into the framebuffer, lit as the exact
// integrator lights them, with transmittance 0, and into an image of the
// nearest hit's ray parameter per pixel (a depth test on the depth along the
// view picks it). The renderer's volume pass reads that image and ends each
// ray there, so the light composited over the surface is the volume's in
// front of it: the projected-tetrahedra fragments (pt.frag with VKVR_OBJECTS,
// pt_objects.glsl; objects=depth_test is VTK's cheaper choice) and the ray
// marcher's rays (raymarch.comp with VKVR_OBJECTS). Isosurfaces of the field
// the renderer draws are crossed there (PT: linear in a tet, so the crossing
// and its normal are exact; the ray marcher: each cell piece's cubic's
// roots); the opaque ones of another field are meshed here
// (mesh/marching_tetrahedra.h) and drawn with the meshes.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan_raii.hpp>

#include "camera/camera.h"
#include "mesh/objects.h"
#include "vk/context.h"

namespace vkvr::gpu {

// Whether the renderer crosses the isosurface itself: its field is one of
// `volumes`, those it draws (else the pass meshes it).
bool crossedInVolume(const IsosurfaceField& f, const std::vector<Volume>& volumes);

// InputError, naming the key, for an isosurface the pass would mesh but not
// exactly: of a trilinear grid (unless `split`: its tet split's surface
// approximates it) or semi-transparent (meshes are opaque). method: "method
// pt"; drawn: what the renderer does to its field ("project"); splitAdvice:
// how to ask for the split ("" where there is none); crossing: where it
// composites semi-transparent ones.
void checkMeshedIsosurface(const std::string& source, const IsosurfaceField& f, const std::string& method,
                           const std::string& drawn, bool split, const std::string& splitAdvice,
                           const std::string& crossing);

// The renderer's set of the objects (pt_objects.glsl, pt.vert; raymarch.comp):
// 0 the hit image, 1 the isosurface table (hitStages), 2 the tets'
// isosurface texels (tetStages).
vk::raii::DescriptorSetLayout objectSetLayout(const vk::raii::Device& dev, vk::ShaderStageFlags hitStages,
                                              vk::ShaderStageFlags tetStages);

// Whether the objects need the lighting table (an object is lit).
bool objectsLit(const SceneObjects& objects);

// The opaque-mesh pipeline for one framebuffer format, kept from frame to frame.
struct OpaqueMeshPipeline {
  OpaqueMeshPipeline(const Context& ctx, const vk::raii::PipelineCache& cache, vk::Format format);
  vk::Format format;
  vk::raii::RenderPass renderPass{nullptr};
  vk::raii::DescriptorSetLayout setLayout{nullptr};  // the lighting table, the triangle table
  vk::raii::PipelineLayout layout{nullptr};
  vk::raii::Pipeline pipeline{nullptr};
};

// One frame's objects: the meshes' vertices, the hit image, the descriptor sets.
class ObjectPass {
 public:
  // volumes: the ones the renderer draws (PT: merged in this order);
  // rendererSetLayout: objectSetLayout's; lighting: the frame's lighting
  // table (shaders/shading.glsl); colour: the framebuffer's view.
  ObjectPass(const Context& ctx, const OpaqueMeshPipeline& pipeline, vk::DescriptorSetLayout rendererSetLayout,
             const Camera& camera, const SceneObjects& objects, const std::vector<Volume>& volumes,
             const Buffer& lighting, const vk::raii::ImageView& colour);
  // Draws the meshes (colour from ColorAttachmentOptimal to the same) and
  // makes the hit image readable by the tets' fragments and compute shaders.
  void record(const vk::raii::CommandBuffer& cb) const;
  vk::DescriptorSet rendererSet() const { return *sets_[1]; }
  vk::DeviceSize bytes() const { return bytes_; }
  static constexpr uint32_t kCameraVectors = 6;  // opaque_mesh.frag's OpaqueCamera

 private:
  Image makeImage(const Context& ctx, vk::Format format, vk::ImageUsageFlags usage, vk::ImageAspectFlags aspect);

  const OpaqueMeshPipeline& pipeline_;
  uint32_t width_, height_, vertices_ = 0;
  glm::vec4 push_[kCameraVectors];
  Buffer vertexBuf_, triangleBuf_, isoTableBuf_, tetIsoBuf_;
  Image hit_, depth_;
  vk::raii::BufferView isoTableView_{nullptr}, tetIsoView_{nullptr}, lightingView_{nullptr};
  vk::raii::Framebuffer framebuffer_{nullptr};
  vk::raii::DescriptorPool pool_{nullptr};
  vk::raii::DescriptorSets sets_{nullptr};  // 0: the opaque pipeline's, 1: the renderer's (objectSetLayout)
  vk::DeviceSize bytes_ = 0;
};

}  // namespace vkvr::gpu
