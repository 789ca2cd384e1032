#include "vk/object_pass.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "mesh/marching_tetrahedra.h"
#include "optics/shading.h"
#include "spirv.h"
#include "util/error.h"

namespace vkvr::gpu {
namespace {

constexpr vk::Format kHitFormat = vk::Format::eR32Sfloat, kDepthFormat = vk::Format::eD32Sfloat;
constexpr float kNoHit = 3e38f;  // pt_objects.glsl: no opaque surface on this pixel's ray

// opaque_mesh.frag's triangle table: texels per triangle.
constexpr size_t kTriangleTexels = 9;

bool sameField(const Volume& a, const Volume& b) {
  return a.location == b.location && a.scalar == b.scalar && a.mesh.points == b.mesh.points && a.mesh.tets == b.mesh.tets;
}

// Which isosurfaces the renderer crosses (the others are meshed), and per
// drawn volume the crossed ones whose field is that volume's, as bits
// numbered among the crossed ones: bit i is entry i of the shader's table.
struct IsosurfaceRoutes {
  std::vector<bool> crossed;    // per objects.isosurfaces
  std::vector<uint32_t> masks;  // per volume
};
IsosurfaceRoutes routeIsosurfaces(const SceneObjects& objects, const std::vector<Volume>& volumes) {
  IsosurfaceRoutes r{{}, std::vector<uint32_t>(volumes.size(), 0)};
  uint32_t bit = 0;
  for (const IsosurfaceField& f : objects.isosurfaces) {
    r.crossed.push_back(crossedInVolume(f, volumes));
    if (!r.crossed.back()) continue;
    for (size_t v = 0; v < volumes.size(); ++v)
      if (std::any_of(f.volumes.begin(), f.volumes.end(), [&](const Volume& w) { return sameField(w, volumes[v]); }))
        r.masks[v] |= 1u << bit;
    ++bit;
  }
  return r;
}

// An opaque isosurface of a field the renderer does not draw, as triangles: exact in
// linear tets, the lattice's tet split's surface for a trilinear grid
// (isosurface=split; mesh/marching_tetrahedra.h).
TriangleMesh isosurfaceMesh(const IsosurfaceField& f) {
  TriangleMesh m;
  for (const Volume& vol : f.volumes) {
    const TriangleMesh part = marchingTetrahedra(vol, f.value);
    const auto base = int32_t(m.points.size());
    m.points.insert(m.points.end(), part.points.begin(), part.points.end());
    for (const auto& t : part.triangles) m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
  }
  return m;
}

// The clip position of a point relative to the eye, in double, as
// tet_project.comp's screenOf and clipOf make it for the tets (w = depth in
// perspective, so that the interpolation is perspective-correct; a point
// behind the eye keeps its homogeneous coordinates and is clipped).
glm::vec4 clipOf(const Camera& camera, const glm::dvec3& q) {
  const ViewSpec& view = camera.view();
  const double ox = camera.sampleOffset(), oy = camera.bottomLeftOrigin() ? 1.0 - ox : ox;
  const double x = glm::dot(q, camera.u()), y = glm::dot(q, camera.v()), z = glm::dot(q, -camera.w());
  const bool persp = camera.perspective();
  const double w = persp ? z : 1.0, hx = persp ? x * view.view_plane_distance : x,
               hy = persp ? y * view.view_plane_distance : y;
  const double W = camera.width(), H = camera.height();
  const double sx = (hx - view.left * w) / (view.right - view.left) * W + (0.5 - ox) * w;
  const double sy = (view.top * w - hy) / (view.top - view.bottom) * H + (0.5 - oy) * w;
  return glm::vec4(float(2.0 * sx / W - w), float(2.0 * sy / H - w), float(0.5 * w), float(w));
}

// The rasterizer snaps corners to its sub-pixel grid (1/256 pixel on
// lavapipe), so a triangle drawn as given could miss samples it covers; the
// fragment decides coverage exactly (opaque_mesh.frag), so the drawn triangle
// is pushed out by kDilation pixels (mitred, clamped at sharp corners), as
// tet_project.comp does the tets' hulls. Triangles reaching behind the eye
// are clipped by the rasterizer and drawn as given.
constexpr double kDilation = 1.0 / 64.0;
void dilate(std::array<glm::vec4, 3>& clip, double width, double height) {
  glm::dvec2 s[3];
  for (int k = 0; k < 3; ++k) {
    if (!(clip[size_t(k)].w > 0)) return;
    s[k] = glm::dvec2(clip[size_t(k)]) / double(clip[size_t(k)].w) * glm::dvec2(0.5 * width, 0.5 * height);  // pixels
  }
  const auto cross2 = [](glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; };
  const double area = cross2(s[1] - s[0], s[2] - s[0]);
  if (area == 0) return;  // seen edge-on: no ray meets it (the rasterizer drops it too)
  const double orient = area > 0 ? 1.0 : -1.0;
  for (int k = 0; k < 3; ++k) {
    const glm::dvec2 e0 = s[k] - s[(k + 2) % 3], e1 = s[(k + 1) % 3] - s[k];
    const glm::dvec2 n0 = orient * glm::normalize(glm::dvec2(e0.y, -e0.x)),
                     n1 = orient * glm::normalize(glm::dvec2(e1.y, -e1.x));
    const glm::dvec2 moved = s[k] + kDilation * (n0 + n1) / std::max(1.0 + glm::dot(n0, n1), 0.25);
    glm::vec4& c = clip[size_t(k)];
    c.x = float(moved.x / (0.5 * width) * c.w);
    c.y = float(moved.y / (0.5 * height) * c.w);
  }
}

}  // namespace

bool crossedInVolume(const IsosurfaceField& f, const std::vector<Volume>& volumes) {
  return !f.empty && std::all_of(f.volumes.begin(), f.volumes.end(), [&](const Volume& w) {
    return std::any_of(volumes.begin(), volumes.end(), [&](const Volume& v) { return sameField(w, v); });
  });
}

void checkMeshedIsosurface(const std::string& source, const IsosurfaceField& f, const std::string& method,
                           const std::string& drawn, bool split, const std::string& splitAdvice,
                           const std::string& crossing) {
  const std::string at = "/objects/" + std::to_string(f.object);
  if (!split && std::any_of(f.volumes.begin(), f.volumes.end(), [](const Volume& v) { return v.trilinear(); }))
    throw InputError(source, at + "/grid",
                     method + " draws the isosurface of a field it does not " + drawn +
                         " as marching-tetrahedra triangles, exact in linear tets only; give that grid "
                         "\"interpolation\": \"linear\" (its conforming tet split), " + splitAdvice +
                         "or use method exact");
  if (f.opacity < 1)
    throw InputError(source, at + "/opacity",
                     method + " composites semi-transparent isosurfaces " + crossing +
                         ", and this one's field is another (a second field, a derived one or a grid of its own); use "
                         "opacity 1 or method exact");
}

vk::raii::DescriptorSetLayout objectSetLayout(const vk::raii::Device& dev, vk::ShaderStageFlags hitStages,
                                              vk::ShaderStageFlags tetStages) {
  const std::array<vk::DescriptorSetLayoutBinding, 3> bindings = {
      vk::DescriptorSetLayoutBinding(0, vk::DescriptorType::eStorageImage, 1, hitStages),
      vk::DescriptorSetLayoutBinding(1, vk::DescriptorType::eUniformTexelBuffer, 1, hitStages),
      vk::DescriptorSetLayoutBinding(2, vk::DescriptorType::eUniformTexelBuffer, 1, tetStages)};
  return vk::raii::DescriptorSetLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
}

bool objectsLit(const SceneObjects& objects) {
  return std::any_of(objects.surfaces.begin(), objects.surfaces.end(), [](const auto& s) { return s.shaded; }) ||
         std::any_of(objects.isosurfaces.begin(), objects.isosurfaces.end(),
                     [](const auto& f) { return f.shaded && !f.empty; });
}

OpaqueMeshPipeline::OpaqueMeshPipeline(const Context& ctx, const vk::raii::PipelineCache& cache, vk::Format fmt)
    : format(fmt) {
  const vk::raii::Device& dev = ctx.device();
  // Colour: load the background, keep it; hit: cleared to "none"; depth: cleared to the far plane.
  const std::array<vk::AttachmentDescription, 3> attachments = {
      vk::AttachmentDescription({}, fmt, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eLoad,
                                vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare,
                                vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eColorAttachmentOptimal,
                                vk::ImageLayout::eColorAttachmentOptimal),
      vk::AttachmentDescription({}, kHitFormat, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear,
                                vk::AttachmentStoreOp::eStore, vk::AttachmentLoadOp::eDontCare,
                                vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined, vk::ImageLayout::eGeneral),
      vk::AttachmentDescription({}, kDepthFormat, vk::SampleCountFlagBits::e1, vk::AttachmentLoadOp::eClear,
                                vk::AttachmentStoreOp::eDontCare, vk::AttachmentLoadOp::eDontCare,
                                vk::AttachmentStoreOp::eDontCare, vk::ImageLayout::eUndefined,
                                vk::ImageLayout::eDepthStencilAttachmentOptimal)};
  const std::array<vk::AttachmentReference, 2> colorRefs = {
      vk::AttachmentReference(0, vk::ImageLayout::eColorAttachmentOptimal),
      vk::AttachmentReference(1, vk::ImageLayout::eColorAttachmentOptimal)};
  const vk::AttachmentReference depthRef(2, vk::ImageLayout::eDepthStencilAttachmentOptimal);
  const vk::SubpassDescription subpass({}, vk::PipelineBindPoint::eGraphics, {}, colorRefs, {}, &depthRef);
  const std::array<vk::SubpassDependency, 2> dependencies = {
      vk::SubpassDependency(VK_SUBPASS_EXTERNAL, 0,
                            vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eTransfer,
                            vk::PipelineStageFlagBits::eColorAttachmentOutput | vk::PipelineStageFlagBits::eEarlyFragmentTests,
                            vk::AccessFlagBits::eColorAttachmentWrite | vk::AccessFlagBits::eTransferWrite,
                            vk::AccessFlagBits::eColorAttachmentRead | vk::AccessFlagBits::eColorAttachmentWrite |
                                vk::AccessFlagBits::eDepthStencilAttachmentWrite),
      // The hit image, read by the tets' fragments; the colour, blended into by them.
      vk::SubpassDependency(0, VK_SUBPASS_EXTERNAL, vk::PipelineStageFlagBits::eColorAttachmentOutput,
                            vk::PipelineStageFlagBits::eFragmentShader | vk::PipelineStageFlagBits::eColorAttachmentOutput,
                            vk::AccessFlagBits::eColorAttachmentWrite,
                            vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eColorAttachmentRead |
                                vk::AccessFlagBits::eColorAttachmentWrite)};
  renderPass = vk::raii::RenderPass(dev, vk::RenderPassCreateInfo({}, attachments, subpass, dependencies));

  const std::array<vk::DescriptorSetLayoutBinding, 2> bindings = {
      vk::DescriptorSetLayoutBinding(0, vk::DescriptorType::eUniformTexelBuffer, 1, vk::ShaderStageFlagBits::eFragment),
      vk::DescriptorSetLayoutBinding(1, vk::DescriptorType::eStorageBuffer, 1, vk::ShaderStageFlagBits::eFragment)};
  setLayout = vk::raii::DescriptorSetLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  const vk::PushConstantRange push(vk::ShaderStageFlagBits::eFragment, 0, ObjectPass::kCameraVectors * sizeof(glm::vec4));
  layout = vk::raii::PipelineLayout(dev, vk::PipelineLayoutCreateInfo({}, *setLayout, push));

  const vk::raii::ShaderModule vert = shaderModule(ctx, spirv::kopaque_mesh_vert);
  const vk::raii::ShaderModule frag = shaderModule(ctx, spirv::kopaque_mesh_frag);
  const std::array<vk::PipelineShaderStageCreateInfo, 2> stages = {
      vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eVertex, *vert, "main"),
      vk::PipelineShaderStageCreateInfo({}, vk::ShaderStageFlagBits::eFragment, *frag, "main")};
  const vk::VertexInputBindingDescription binding(0, sizeof(glm::vec4), vk::VertexInputRate::eVertex);
  const vk::VertexInputAttributeDescription attribute(0, 0, vk::Format::eR32G32B32A32Sfloat, 0);
  const vk::PipelineVertexInputStateCreateInfo vertexInput({}, binding, attribute);
  const vk::PipelineInputAssemblyStateCreateInfo assembly({}, vk::PrimitiveTopology::eTriangleList);
  const vk::PipelineViewportStateCreateInfo viewportState({}, 1, nullptr, 1, nullptr);
  const std::array<vk::DynamicState, 2> dynamicStates = {vk::DynamicState::eViewport, vk::DynamicState::eScissor};
  const vk::PipelineDynamicStateCreateInfo dynamic({}, dynamicStates);
  const vk::PipelineRasterizationStateCreateInfo raster({}, false, false, vk::PolygonMode::eFill, vk::CullModeFlagBits::eNone,
                                                        vk::FrontFace::eCounterClockwise, false, 0, 0, 0, 1.0f);
  const vk::PipelineMultisampleStateCreateInfo multisample({}, vk::SampleCountFlagBits::e1);
  // Less: at equal depth the surface drawn first (the earlier object, the lower triangle) stays.
  const vk::PipelineDepthStencilStateCreateInfo depth({}, true, true, vk::CompareOp::eLess);
  const auto all = vk::ColorComponentFlagBits::eR | vk::ColorComponentFlagBits::eG | vk::ColorComponentFlagBits::eB |
                   vk::ColorComponentFlagBits::eA;
  const std::array<vk::PipelineColorBlendAttachmentState, 2> blends = {
      vk::PipelineColorBlendAttachmentState(false, {}, {}, {}, {}, {}, {}, all),
      vk::PipelineColorBlendAttachmentState(false, {}, {}, {}, {}, {}, {}, vk::ColorComponentFlagBits::eR)};
  const vk::PipelineColorBlendStateCreateInfo blendState({}, false, vk::LogicOp::eCopy, blends);
  const vk::GraphicsPipelineCreateInfo info({}, stages, &vertexInput, &assembly, nullptr, &viewportState, &raster,
                                            &multisample, &depth, &blendState, &dynamic, *layout, *renderPass, 0);
  pipeline = vk::raii::Pipeline(dev, cache, info);
}

Image ObjectPass::makeImage(const Context& ctx, vk::Format format, vk::ImageUsageFlags usage,
                                 vk::ImageAspectFlags aspect) {
  Image i(ctx,
               vk::ImageCreateInfo({}, vk::ImageType::e2D, format, vk::Extent3D(width_, height_, 1), 1, 1,
                                   vk::SampleCountFlagBits::e1, vk::ImageTiling::eOptimal, usage),
               vk::ImageViewType::e2D, aspect);
  bytes_ += i.size;
  return i;
}

ObjectPass::ObjectPass(const Context& ctx, const OpaqueMeshPipeline& pipeline, vk::DescriptorSetLayout rendererSetLayout,
                       const Camera& camera, const SceneObjects& objects, const std::vector<Volume>& volumes,
                       const Buffer& lighting, const vk::raii::ImageView& colour)
    : pipeline_(pipeline), width_(uint32_t(camera.width())), height_(uint32_t(camera.height())) {
  const vk::raii::Device& dev = ctx.device();
  const glm::dvec3 eye = camera.eye();
  const ViewSpec& view = camera.view();
  const double ox = camera.sampleOffset(), oy = camera.bottomLeftOrigin() ? 1.0 - ox : ox;
  push_[0] = glm::vec4(glm::vec3(camera.u()), 0.0f);
  push_[1] = glm::vec4(glm::vec3(camera.v()), 0.0f);
  push_[2] = glm::vec4(glm::vec3(camera.w()), 0.0f);
  push_[3] = glm::vec4(float(view.left), float(view.right), float(view.bottom), float(view.top));
  push_[4] = glm::vec4(float(width_), float(height_), float(0.5 - ox), float(0.5 - oy));
  push_[5] = glm::vec4(float(view.near), float(view.far), float(view.view_plane_distance), camera.perspective() ? 1.0f : 0.0f);

  // The meshes' triangles, then the opaque isosurfaces of fields the renderer
  // does not draw: three dilated clip corners each, and opaque_mesh.frag's
  // table (corners in ascending id order, as the exact integrator takes them).
  const IsosurfaceRoutes routes = routeIsosurfaces(objects, volumes);
  std::vector<OpaqueSurface> meshed;
  for (size_t i = 0; i < objects.isosurfaces.size(); ++i) {
    const IsosurfaceField& f = objects.isosurfaces[i];
    if (!f.empty && !routes.crossed[i]) {
      meshed.emplace_back();
      meshed.back().mesh = isosurfaceMesh(f);
      meshed.back().color = f.color;
      meshed.back().shaded = f.shaded;
    }
  }
  std::vector<glm::vec4> vertices, triangles;
  const std::vector<OpaqueSurface>* lists[] = {&objects.surfaces, &meshed};
  for (const std::vector<OpaqueSurface>* list : lists) {
    for (const OpaqueSurface& s : *list) {
      const glm::vec4 color(glm::vec3(s.color), s.shaded ? 1.0f : 0.0f);
      for (size_t t = 0; t < s.mesh.triangles.size(); ++t) {
        const auto& tri = s.mesh.triangles[t];
        std::array<glm::vec4, 3> clip;
        for (size_t k = 0; k < 3; ++k) clip[k] = clipOf(camera, s.mesh.points[size_t(tri[k])] - eye);
        dilate(clip, width_, height_);
        vertices.insert(vertices.end(), clip.begin(), clip.end());
        std::array<size_t, 3> order = {0, 1, 2};
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return tri[a] < tri[b]; });
        const glm::dvec3 face = faceNormal(s.mesh, t);
        glm::dvec3 p[3];
        for (size_t k = 0; k < 3; ++k) p[k] = s.mesh.points[size_t(tri[order[k]])];
        const glm::dvec3 e01 = p[1] - p[0], e02 = p[2] - p[0], e12 = p[2] - p[1];
        for (size_t k = 0; k < 3; ++k) triangles.emplace_back(glm::vec3(p[k] - eye), float(e01[int(k)]));
        triangles.emplace_back(glm::vec3(e02), 0.0f);
        triangles.emplace_back(glm::vec3(e12), 0.0f);
        for (size_t k : order) {
          const glm::dvec3 n = s.vertexNormals ? s.mesh.cornerNormals[t][k] : face;
          const double len = glm::length(n);
          triangles.emplace_back(len > 0 ? glm::vec3(n / len) : glm::vec3(0.0f), 0.0f);
        }
        triangles.push_back(color);
      }
    }
  }
  vertices_ = uint32_t(vertices.size());
  vertexBuf_ = Buffer(ctx, sizeof(glm::vec4) * std::max<size_t>(vertices.size(), 1),
                      vk::BufferUsageFlagBits::eVertexBuffer, true);
  if (!vertices.empty()) std::memcpy(vertexBuf_.mapped, vertices.data(), sizeof(glm::vec4) * vertices.size());
  if (triangles.empty()) triangles.resize(kTriangleTexels);
  triangleBuf_ = Buffer(ctx, sizeof(glm::vec4) * triangles.size(), vk::BufferUsageFlagBits::eStorageBuffer, true);
  std::memcpy(triangleBuf_.mapped, triangles.data(), sizeof(glm::vec4) * triangles.size());

  // The isosurfaces' table and, per tet of the merged mesh, -grad s/|grad s|
  // (the exact integrator's gradientNormal with floor 0) and its isosurfaces.
  std::vector<glm::vec4> table = {glm::vec4(0.0f)};
  for (size_t i = 0; i < objects.isosurfaces.size(); ++i) {
    const IsosurfaceField& f = objects.isosurfaces[i];
    if (!routes.crossed[i]) continue;  // empty or meshed: no bit, so no entry
    table.push_back(glm::vec4(float(f.value), float(f.opacity), f.shaded ? 1.0f : 0.0f, 0.0f));
    table.push_back(glm::vec4(glm::vec3(f.color), 0.0f));
    table[0].x += 1.0f;
  }
  const std::vector<uint32_t>& masks = routes.masks;
  std::vector<glm::vec4> tetIso;
  for (size_t v = 0; v < volumes.size(); ++v) {
    if (!masks[v]) {
      tetIso.resize(tetIso.size() + volumes[v].mesh.tets.size(), glm::vec4(0.0f));
      continue;
    }
    for (const glm::dvec3& g : tetGradients(volumes[v].mesh, volumes[v].scalar)) {
      const std::optional<glm::dvec3> n = gradientNormal(g, 0.0);
      tetIso.push_back(glm::vec4(n ? glm::vec3(*n) : glm::vec3(0.0f), float(masks[v])));
    }
  }
  if (tetIso.empty()) tetIso.push_back(glm::vec4(0.0f));
  const auto texel = vk::BufferUsageFlagBits::eUniformTexelBuffer;
  isoTableBuf_ = Buffer(ctx, sizeof(glm::vec4) * table.size(), texel, true);
  std::memcpy(isoTableBuf_.mapped, table.data(), sizeof(glm::vec4) * table.size());
  tetIsoBuf_ = Buffer(ctx, sizeof(glm::vec4) * tetIso.size(), texel, true);
  std::memcpy(tetIsoBuf_.mapped, tetIso.data(), sizeof(glm::vec4) * tetIso.size());
  auto texels = [&dev](const Buffer& b) {
    return vk::raii::BufferView(dev, vk::BufferViewCreateInfo({}, *b.buffer, vk::Format::eR32G32B32A32Sfloat, 0, VK_WHOLE_SIZE));
  };
  isoTableView_ = texels(isoTableBuf_);
  tetIsoView_ = texels(tetIsoBuf_);
  lightingView_ = texels(lighting);

  hit_ = makeImage(ctx, kHitFormat, vk::ImageUsageFlagBits::eColorAttachment | vk::ImageUsageFlagBits::eStorage,
                   vk::ImageAspectFlagBits::eColor);
  depth_ = makeImage(ctx, kDepthFormat, vk::ImageUsageFlagBits::eDepthStencilAttachment, vk::ImageAspectFlagBits::eDepth);
  bytes_ += vertexBuf_.size + triangleBuf_.size + isoTableBuf_.size + tetIsoBuf_.size;
  const std::array<vk::ImageView, 3> views = {*colour, *hit_.view, *depth_.view};
  framebuffer_ = vk::raii::Framebuffer(dev, vk::FramebufferCreateInfo({}, *pipeline.renderPass, views, width_, height_, 1));

  const std::array<vk::DescriptorPoolSize, 3> sizes = {vk::DescriptorPoolSize(vk::DescriptorType::eUniformTexelBuffer, 3),
                                                       vk::DescriptorPoolSize(vk::DescriptorType::eStorageBuffer, 1),
                                                       vk::DescriptorPoolSize(vk::DescriptorType::eStorageImage, 1)};
  pool_ = vk::raii::DescriptorPool(dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 2, sizes));
  const std::array<vk::DescriptorSetLayout, 2> layouts = {*pipeline.setLayout, rendererSetLayout};
  sets_ = vk::raii::DescriptorSets(dev, vk::DescriptorSetAllocateInfo(*pool_, layouts));
  const vk::DescriptorImageInfo hitInfo({}, *hit_.view, vk::ImageLayout::eGeneral);
  const std::array<vk::BufferView, 3> bufferViews = {*lightingView_, *isoTableView_, *tetIsoView_};
  const auto texelType = vk::DescriptorType::eUniformTexelBuffer;
  const vk::DescriptorBufferInfo triangleInfo(*triangleBuf_.buffer, 0, VK_WHOLE_SIZE);
  const std::array<vk::WriteDescriptorSet, 5> writes = {
      vk::WriteDescriptorSet(*sets_[0], 0, 0, 1, texelType, nullptr, nullptr, &bufferViews[0]),
      vk::WriteDescriptorSet(*sets_[0], 1, 0, 1, vk::DescriptorType::eStorageBuffer, nullptr, &triangleInfo),
      vk::WriteDescriptorSet(*sets_[1], 0, 0, 1, vk::DescriptorType::eStorageImage, &hitInfo),
      vk::WriteDescriptorSet(*sets_[1], 1, 0, 1, texelType, nullptr, nullptr, &bufferViews[1]),
      vk::WriteDescriptorSet(*sets_[1], 2, 0, 1, texelType, nullptr, nullptr, &bufferViews[2])};
  dev.updateDescriptorSets(writes, {});
}

void ObjectPass::record(const vk::raii::CommandBuffer& cb) const {
  const std::array<vk::ClearValue, 3> clears = {vk::ClearValue{}, vk::ClearColorValue(std::array<float, 4>{kNoHit, 0, 0, 0}),
                                                vk::ClearDepthStencilValue(1.0f, 0)};
  const vk::Rect2D area({0, 0}, {width_, height_});
  cb.beginRenderPass(vk::RenderPassBeginInfo(*pipeline_.renderPass, *framebuffer_, area, clears), vk::SubpassContents::eInline);
  if (vertices_) {
    cb.bindPipeline(vk::PipelineBindPoint::eGraphics, *pipeline_.pipeline);
    cb.setViewport(0, vk::Viewport(0, 0, float(width_), float(height_), 0, 1));
    cb.setScissor(0, area);
    cb.bindDescriptorSets(vk::PipelineBindPoint::eGraphics, *pipeline_.layout, 0, {*sets_[0]}, {});
    cb.pushConstants<glm::vec4>(*pipeline_.layout, vk::ShaderStageFlagBits::eFragment, 0, push_);
    cb.bindVertexBuffers(0, {*vertexBuf_.buffer}, {vk::DeviceSize(0)});
    cb.draw(vertices_, 1, 0, 0);
  }
  cb.endRenderPass();
}

}  // namespace vkvr::gpu
