#include "vk/raymarch/raymarch_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "camera/camera.h"
#include "mesh/objects.h"
#include "optics/preintegration_table.h"
#include "optics/shading.h"
#include "spirv.h"
#include "transfer/transfer_function.h"
#include "util/error.h"
#include "util/parallel.h"
#include "vk/context.h"
#include "vk/framebuffer.h"
#include "vk/lighting_texels.h"
#include "vk/object_pass.h"
#include "vk/raymarch/jitter_pattern.h"
#include "vk/raymarch/lattice_storage.h"

namespace vkvr::raymarch {
using gpu::Buffer;
using gpu::Context;
using gpu::ensureSize;

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// raymarch.comp's Frame (std140: vec4 and ivec4 only).
struct FrameBlock {
  glm::vec4 eye, camU, camV, camW, window, viewport, depthRange, boxLo, boxHi;
  glm::ivec4 dims, coordStart;
  glm::vec4 decode, march, empty, preint;
  glm::ivec4 loopProbe, bricks;
  glm::vec4 gradX, gradY, gradZ, posX, posY, posZ, shade;
};
// raymarch.comp's specialization constants, in constant_id order (VkBool32 or int32).
struct SpecConstants {
  uint32_t cells, viewPlanes, jitter;
  int32_t integration;
  uint32_t opacityLinear, correction;
  int32_t filter;
  uint32_t rectilinear, perspective;
  int32_t model, glow;
  uint32_t uniformTable, earlyTermination, volumeInBuffer, skipEmpty;
  int32_t gradient;
  uint32_t perVoxel;
  uint32_t lastSample;  // VKVR_OBJECTS only
  // No shader constants: pick raymarch{_objects}{_shaded}.comp (and key their pipelines).
  uint32_t objects, shaded;
};
constexpr uint32_t kSpecConstants = sizeof(SpecConstants) / 4 - 2;
struct Counters {
  uint32_t samples, cells, cutShort, skipped;
};

constexpr vk::DescriptorType kBindingTypes[] = {
    vk::DescriptorType::eCombinedImageSampler,  // 0: the 3-D image
    vk::DescriptorType::eStorageImage,          // 1: the framebuffer
    vk::DescriptorType::eUniformTexelBuffer,    // 2: transfer function
    vk::DescriptorType::eUniformTexelBuffer,    // 3: jitter tile
    vk::DescriptorType::eUniformTexelBuffer,    // 4: rectilinear coordinates
    vk::DescriptorType::eUniformBuffer,         // 5: Frame
    vk::DescriptorType::eStorageBuffer,         // 6: Counters
    vk::DescriptorType::eUniformTexelBuffer,    // 7: pre-integration table
    vk::DescriptorType::eUniformTexelBuffer,    // 8: the scalar as a texel buffer (LatticeStorage)
    vk::DescriptorType::eUniformTexelBuffer,    // 9: each brick's scalar range (skipping empty space)
    vk::DescriptorType::eUniformTexelBuffer,    // 10: lighting (shaders/shading.glsl; lit frames only)
};
constexpr uint32_t kBindings = std::size(kBindingTypes);

// preset=vtk_gpu: the precision the file stores, as VTK uploads its data.
VolumeFormat storedFormat(const std::string& sampleType) {
  if (sampleType == "uint8" || sampleType == "int8") return VolumeFormat::R8;
  if (sampleType == "uint16" || sampleType == "int16") return VolumeFormat::R16;
  return VolumeFormat::R32f;
}

void checkSupported(const Spec& spec, const std::vector<Volume>& volumes, const Approximations& a, const Context& ctx) {
  const std::string src = spec.source.string();
  if (spec.transfer_function.points.empty())
    throw InputError(src, "/transfer_function/points", "the ray marcher needs at least one point");
  if (spec.image.samples_per_pixel != 1)
    throw InputError(src, "/image/samples_per_pixel", "method raymarch casts one ray per pixel");
  for (size_t n = 0; n < spec.dataset.grids.size(); ++n)
    if (spec.dataset.grids[n].interpolation != "trilinear")
      throw InputError(src, "/dataset/grids/" + std::to_string(n) + "/interpolation",
                       "method raymarch marches a regular or rectilinear lattice under trilinear interpolation; set "
                       "\"trilinear\" (or use method pt for its tet split)");
  if (volumes.size() != 1)
    throw InputError(src, "/dataset/grids",
                     "method raymarch renders one lattice; this spec makes " + std::to_string(volumes.size()) +
                         " volumes (grids and their mirror images); use method exact");
  const Volume& v = volumes.front();
  if (gridShaded(spec, v.grid) && a.step == Step::Fixed && a.integration == Integration::PreIntegrated &&
      spec.optical_model.model != OpticalModel::AbsorptionEmission)
    throw InputError(src, "/renderer/approximations/integration",
                     "preint:N shades a step's integrated light (D E + S (1 - T)), which holds under "
                     "absorption_emission only; use integration=riemann or trapezoid, or step=cells");
  if (!v.trilinear())
    throw InputError(src, "/dataset/grids/0/interpolation",
                     "method raymarch marches a regular or rectilinear lattice under trilinear interpolation; this "
                     "volume is a tetrahedral mesh");
  if (v.location != FieldLocation::Vertex)
    throw InputError(src, "/dataset/grids/0/location",
                     "method raymarch interpolates point samples; a cell field needs method exact");
  const uint32_t maxDim = ctx.limits().maxImageDimension3D;
  for (int axis = 0; axis < 3; ++axis)
    if (uint32_t(v.lattice->dims[size_t(axis)]) > maxDim)
      throw InputError(src, "/dataset/grids/0",
                       "the lattice has " + std::to_string(v.lattice->dims[size_t(axis)]) + " samples along an axis; this "
                       "device's 3-D images hold at most " + std::to_string(maxDim) + "; use method exact");
  const VolumeFormat format = a.volumeAsStored ? storedFormat(v.lattice->sampleType) : a.volume;
  const auto features = ctx.physicalDevice().getFormatProperties(formatOf(format)).optimalTilingFeatures;
  if (a.step == Step::Fixed && a.filter == Filter::Hardware &&
      !(features & vk::FormatFeatureFlagBits::eSampledImageFilterLinear))
    throw InputError(src, "/renderer/approximations/filter",
                     std::string("this device has no linear filter for ") + nameOf(format) +
                         " images; use filter=trilinear or another volume=");
}

// InputError, naming the key, for objects the ray marcher cannot draw: more
// than kMaxIsosurfaces isosurfaces of the field it marches (crossed per cell
// piece, raymarch_objects.glsl), one the object pass cannot mesh exactly
// (vk/object_pass.h; isosurface=split meshes a trilinear grid's tet split),
// and surface_step=last_sample without a surface to stop at.
constexpr int kMaxIsosurfaces = 4;  // raymarch_objects.glsl's kMaxCrossings / 3
void checkObjects(const Spec& spec, const SceneObjects& objects, const std::vector<Volume>& volumes,
                  const Approximations& a) {
  const std::string src = spec.source.string();
  if (objects.empty() && a.surfaceStep == SurfaceStep::LastSample)
    throw InputError(src, "/renderer/approximations/surface_step",
                     "says where a ray stops in front of an opaque object, and this spec has none; leave it out");
  int crossed = 0;
  for (const IsosurfaceField& f : objects.isosurfaces) {
    if (f.empty) continue;  // loadObjects warned: nothing to draw
    if (gpu::crossedInVolume(f, volumes)) {
      if (++crossed > kMaxIsosurfaces)
        throw InputError(src, "/objects/" + std::to_string(f.object),
                         "method raymarch crosses at most " + std::to_string(kMaxIsosurfaces) +
                             " isosurfaces of the field it marches per frame; use method exact for more");
      continue;
    }
    if (f.opacity < 1)
      throw InputError(src, "/objects/" + std::to_string(f.object) + "/opacity",
                       "method raymarch draws the isosurface of a field it does not march as an opaque mesh; use "
                       "opacity 1 or method exact");
    gpu::checkMeshedIsosurface(src, f, "method raymarch", "march", a.isosurface == IsosurfaceMesh::Split,
                               "approximate the trilinear surface by the split's (--approx isosurface=split) ", "");
  }
}

// The lattice's smallest cell edge in world units (the unit of "vox").
double smallestCellEdge(const RegularGrid& g, const glm::dmat4& worldFromLattice) {
  double edge = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double scale = glm::length(glm::dvec3(worldFromLattice[a]));
    const auto& c = g.coords[size_t(a)];
    for (size_t i = 0; i + 1 < c.size(); ++i) edge = std::min(edge, (c[i + 1] - c[i]) * scale);
  }
  return edge;
}

// The transfer function as the shader reads it: the spec's points, or N
// equally spaced entries of it over the data's range (tf_table=N).
TransferFunctionSpec shaderTransferFunction(const Spec& spec, const Approximations& a, double sMin, double sMax) {
  if (!a.tfTable) return spec.transfer_function;
  const TransferFunction exact(spec.transfer_function);
  TransferFunctionSpec baked;
  baked.color_model = spec.transfer_function.color_model;
  const double hi = sMax > sMin ? sMax : sMin + 1.0;
  for (int i = 0; i < a.tfTable; ++i) {
    TransferPoint p;
    p.s = sMin + (hi - sMin) * i / (a.tfTable - 1);
    const TransferSample v = exact.evaluate(p.s);
    p.color = v.color;
    p.extinction = v.extinction;
    baked.points.push_back(p);
  }
  return baked;
}

// Scalars at and below frame.empty.x, and at and above .y, where the table
// neither attenuates nor glows: step=cells steps over cells whose range lies
// there.
glm::vec2 emptyRange(const TransferFunctionSpec& tf, const OpticalModelSpec& optics) {
  const auto zero = [&](const TransferPoint& p) {
    const bool attenuates = optics.model != OpticalModel::EmissionOnly && p.extinction > 0;
    const bool glows = optics.model != OpticalModel::AbsorptionOnly &&
                       (optics.glow == Glow::WilliamsMax ? p.extinction > 0 : p.color != glm::dvec3(0.0));
    return !attenuates && !glows;
  };
  const auto& pts = tf.points;
  const float inf = std::numeric_limits<float>::infinity();
  glm::vec2 r(-inf, inf);
  size_t k = 0;
  while (k < pts.size() && zero(pts[k])) ++k;
  if (k == pts.size()) return glm::vec2(inf, -inf);  // zero everywhere
  if (k > 0) {
    // The table is zero up to point k - 1; a discontinuity there belongs to the point after it.
    const float s = float(pts[k - 1].s);
    r.x = pts[k].s == pts[k - 1].s ? std::nextafter(s, -inf) : s;
    if (double(r.x) >= pts[k].s) r.x = std::nextafter(r.x, -inf);
  }
  size_t j = pts.size();
  while (j > 0 && zero(pts[j - 1])) --j;
  if (j < pts.size()) {
    const float s = float(pts[j].s);
    r.y = double(s) <= pts[j - 1].s ? std::nextafter(s, inf) : s;
  }
  return r;
}

// Cells per brick edge for skipping empty space with fixed steps.
constexpr int kBrickCells = 8;

// Each brick's (min, max) scalar over its points (a brick of kBrickCells^3
// cells and the points that bound them), widened by the rounding of the
// volume's storage (r8, r16: up to a step of its range) and a little more
// for the shader's float interpolation, so that a brick the shader finds
// empty is: every sample in it interpolates corners within the range.
std::vector<glm::vec2> brickRanges(const Volume& vol, glm::ivec3 count, VolumeFormat format, double sMin, double sMax) {
  const auto& d = vol.lattice->dims;
  const double range = sMax - sMin;
  const double widen = (format == VolumeFormat::R8 ? range / 255.0 : format == VolumeFormat::R16 ? range / 65535.0 : 0.0) +
                       1e-5 * (std::fabs(sMin) + std::fabs(sMax) + range);
  std::vector<glm::vec2> out(size_t(count.x) * count.y * count.z);
  parallelRanges(uint32_t(count.z), [&](uint32_t begin, uint32_t end) {
    for (int bz = int(begin); bz < int(end); ++bz)
      for (int by = 0; by < count.y; ++by)
        for (int bx = 0; bx < count.x; ++bx) {
          double lo = std::numeric_limits<double>::infinity(), hi = -lo;
          for (int k = bz * kBrickCells; k <= std::min((bz + 1) * kBrickCells, d[2] - 1); ++k)
            for (int j = by * kBrickCells; j <= std::min((by + 1) * kBrickCells, d[1] - 1); ++j) {
              const size_t row = size_t(d[0]) * (size_t(j) + size_t(d[1]) * size_t(k));
              for (int i = bx * kBrickCells; i <= std::min((bx + 1) * kBrickCells, d[0] - 1); ++i) {
                const double v = vol.scalar[row + size_t(i)];
                lo = std::min(lo, v), hi = std::max(hi, v);
              }
            }
          out[size_t(bx) + size_t(count.x) * (size_t(by) + size_t(count.y) * size_t(bz))] =
              glm::vec2(float(lo - widen), float(hi + widen));
        }
  });
  return out;
}

}  // namespace

struct RaymarchRenderer::Pipeline {
  std::vector<char> key;
  vk::raii::DescriptorSetLayout setLayout{nullptr};
  vk::raii::DescriptorSetLayout objectsSetLayout{nullptr};  // set 1, with objects (vk/object_pass.h)
  vk::raii::PipelineLayout layout{nullptr};
  vk::raii::Pipeline pipeline{nullptr};
};

struct RaymarchRenderer::Resources {
  explicit Resources(const Context& ctx) : lattice(ctx) {}
  vk::raii::Sampler linear{nullptr}, nearest{nullptr};
  LatticeStorage lattice;
  Buffer pixels, transfer, jitter, coords, preint, bricks, lighting;
  glm::ivec3 brickCount{0};  // of the lattice in `bricks` (empty: none made yet)
  std::vector<float> jitterTile;  // the tile in `jitter`, for jitterKind/jitterN
  Jitter jitterKind = Jitter::None;
  int jitterN = 0;
};

RaymarchRenderer::RaymarchRenderer(const std::string& device, gpu::FramebufferAccess access)
    : context_(std::make_unique<Context>(device)), access_(access), resources_(std::make_unique<Resources>(*context_)) {
  const auto sampler = [this](vk::Filter filter) {
    const auto clamp = vk::SamplerAddressMode::eClampToEdge;
    return vk::raii::Sampler(context_->device(),
                             vk::SamplerCreateInfo({}, filter, filter, vk::SamplerMipmapMode::eNearest, clamp, clamp, clamp));
  };
  resources_->linear = sampler(vk::Filter::eLinear);
  resources_->nearest = sampler(vk::Filter::eNearest);
}
RaymarchRenderer::~RaymarchRenderer() = default;
std::string RaymarchRenderer::deviceName() const { return context_->info().name; }

const RaymarchRenderer::Pipeline& RaymarchRenderer::pipelineFor(const void* specConstants, size_t size) {
  std::vector<char> key(static_cast<const char*>(specConstants), static_cast<const char*>(specConstants) + size);
  for (const auto& p : pipelines_)
    if (p->key == key) return *p;
  const vk::raii::Device& dev = context_->device();
  auto p = std::make_unique<Pipeline>();
  p->key = key;
  std::vector<vk::DescriptorSetLayoutBinding> bindings;
  for (uint32_t b = 0; b < kBindings; ++b) bindings.emplace_back(b, kBindingTypes[b], 1, vk::ShaderStageFlagBits::eCompute);
  p->setLayout = vk::raii::DescriptorSetLayout(dev, vk::DescriptorSetLayoutCreateInfo({}, bindings));
  const auto* sc = static_cast<const SpecConstants*>(specConstants);
  const bool shaded = sc->shaded != 0, objects = sc->objects != 0;
  std::vector<vk::DescriptorSetLayout> setLayouts = {*p->setLayout};
  if (objects) {
    p->objectsSetLayout = gpu::objectSetLayout(dev, vk::ShaderStageFlagBits::eCompute, vk::ShaderStageFlagBits::eCompute);
    setLayouts.push_back(*p->objectsSetLayout);
  }
  p->layout = vk::raii::PipelineLayout(dev, vk::PipelineLayoutCreateInfo({}, setLayouts));
  std::vector<vk::SpecializationMapEntry> entries;
  for (uint32_t i = 0; i < (objects ? kSpecConstants : kSpecConstants - 1); ++i) entries.emplace_back(i, 4 * i, 4);
  const vk::SpecializationInfo specInfo(uint32_t(entries.size()), entries.data(), size, specConstants);
  // The variants (shaders/CMakeLists.txt): VKVR_SHADED where lit, VKVR_OBJECTS with objects.
  const vk::raii::ShaderModule module = gpu::shaderModule(
      *context_, objects ? (shaded ? spirv::kraymarch_objects_shaded_comp : spirv::kraymarch_objects_comp)
                         : (shaded ? spirv::kraymarch_shaded_comp : spirv::kraymarch_comp));
  p->pipeline = vk::raii::Pipeline(
      dev, nullptr,
      vk::ComputePipelineCreateInfo({}, {{}, vk::ShaderStageFlagBits::eCompute, *module, "main", &specInfo}, *p->layout));
  pipelines_.push_back(std::move(p));
  return *pipelines_.back();
}

RaymarchResult RaymarchRenderer::render(const Spec& spec, const std::vector<Volume>& volumes, const Approximations& a) {
  return render(spec, volumes, spec.objects.empty() ? SceneObjects{} : loadObjects(spec, volumes), a);
}

RaymarchResult RaymarchRenderer::render(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                                        const Approximations& a) {
  const Context& ctx = *context_;
  checkSupported(spec, volumes, a, ctx);
  checkObjects(spec, objects, volumes, a);
  const auto start = Clock::now();
  const vk::raii::Device& dev = ctx.device();
  const std::string src = spec.source.string();
  RaymarchResult result;
  RaymarchStats& st = result.stats;
  Resources& res = *resources_;

  const Volume& vol = volumes.front();
  const RegularGrid& grid = *vol.lattice;
  const Camera camera(spec.view, spec.image);
  const int W = camera.width(), H = camera.height();
  st.rays = int64_t(W) * H;
  st.lattice = grid.dims;

  // The march's space S: index space for a regular lattice (sample (i, j, k)
  // at the integer point), lattice coordinates for a rectilinear one.
  glm::dmat4 sFromLattice(1.0);
  if (!grid.rectilinear)
    for (int ax = 0; ax < 3; ++ax) {
      const auto& c = grid.coords[size_t(ax)];
      const double h = (c.back() - c.front()) / (c.size() - 1);
      sFromLattice[ax][ax] = 1.0 / h;
      sFromLattice[3][ax] = -c.front() / h;
    }
  const glm::dmat4 sFromWorld = sFromLattice * glm::inverse(vol.worldFromLattice);
  const glm::dmat3 sLinear(sFromWorld);

  double sMin = std::numeric_limits<double>::infinity(), sMax = -sMin;
  for (double s : vol.scalar) sMin = std::min(sMin, s), sMax = std::max(sMax, s);
  st.voxel = smallestCellEdge(grid, vol.worldFromLattice);
  double tauMax = 0;
  for (const auto& p : spec.transfer_function.points) tauMax = std::max(tauMax, p.extinction);
  st.opacityUnit = tauMax > 0 ? 1.0 / tauMax : 1.0;
  if (a.step == Step::Fixed) {
    st.stepLength = a.stepInVoxels ? a.stepLength * st.voxel : a.stepLength;
    // A bound on the samples per ray, so that a tiny step is refused, not run for hours.
    glm::dvec3 lo(1e300), hi(-1e300);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::dvec3 l(grid.coords[0][corner & 1 ? grid.coords[0].size() - 1 : 0],
                         grid.coords[1][corner & 2 ? grid.coords[1].size() - 1 : 0],
                         grid.coords[2][corner & 4 ? grid.coords[2].size() - 1 : 0]);
      const glm::dvec3 w = glm::dvec3(vol.worldFromLattice * glm::dvec4(l, 1.0));
      lo = glm::min(lo, w), hi = glm::max(hi, w);
    }
    const double samples = glm::length(hi - lo) / st.stepLength;
    if (!(samples <= 1e6))
      throw InputError(src, "/renderer/approximations/step",
                       "a step of " + std::to_string(st.stepLength) + " world units takes " + std::to_string(samples) +
                           " samples across the volume; at most 1e6 per ray");
  }

  // The scalar on the device, in the chosen precision: r32f holds it, r16 and
  // r8 its place in the data's range (decoded in the shader).
  st.volume = a.volumeAsStored ? storedFormat(grid.sampleType) : a.volume;
  const double range = sMax > sMin ? sMax - sMin : 0.0;
  const glm::vec2 decode = st.volume == VolumeFormat::R32f ? glm::vec2(0.0f, 1.0f) : glm::vec2(float(sMin), float(range));
  const bool hardware = a.step == Step::Fixed && a.filter == Filter::Hardware;
  const bool inBuffer = !hardware && res.lattice.fitsBuffer(vol, st.volume);
  if (!inBuffer && !(ctx.physicalDevice().getFormatProperties(formatOf(st.volume)).optimalTilingFeatures &
                     vk::FormatFeatureFlagBits::eSampledImage))
    throw InputError(src, "/renderer/approximations/volume",
                     std::string("this device can neither sample ") + nameOf(st.volume) +
                         " 3-D images nor hold the lattice in a texel buffer; choose another volume=");
  const auto uploadStart = Clock::now();
  st.volumeUploaded = res.lattice.update(vol, st.volume, inBuffer, sMin, sMax);
  if (st.volumeUploaded) st.uploadMs = msSince(uploadStart);

  const auto setupStart = Clock::now();
  const uint64_t maxTexels = ctx.limits().maxTexelBufferElements;
  const auto texelBuffer = [&](Buffer& b, const void* data, size_t texels, size_t texelSize, const std::string& what) -> Buffer& {
    if (texels > maxTexels)
      throw InputError(src, "/renderer/approximations",
                       what + " needs " + std::to_string(texels) + " texels; this device's texel buffers hold " +
                           std::to_string(maxTexels));
    Buffer& out = ensureSize(b, ctx, std::max<size_t>(texels, 1) * texelSize, vk::BufferUsageFlagBits::eUniformTexelBuffer, true);
    std::memcpy(out.mapped, data, texels * texelSize);
    return out;
  };

  // The transfer function: (rgb, tau) per point, then the points' s and the
  // reciprocal of the gap to the next (raymarch_tf.glsl).
  const TransferFunctionSpec tfSpec = shaderTransferFunction(spec, a, sMin, sMax);
  const int n = int(tfSpec.points.size());
  st.transferPoints = n;
  const std::vector<glm::vec4> tfTexels = transferTexels(tfSpec);
  Buffer& tfBuf = texelBuffer(res.transfer, tfTexels.data(), tfTexels.size(), sizeof(glm::vec4), "the transfer function");

  // The jitter tile, made once per kind and size.
  const bool jittered = a.step == Step::Fixed && a.jitter != Jitter::None;
  if (jittered && (res.jitterKind != a.jitter || res.jitterN != a.jitterTile)) {
    res.jitterTile = jitterPattern(a.jitter, a.jitterTile);
    res.jitterKind = a.jitter;
    res.jitterN = a.jitterTile;
  }
  const float noJitter = 0.0f;
  Buffer& jitterBuf = jittered ? texelBuffer(res.jitter, res.jitterTile.data(), res.jitterTile.size(), 4, "the jitter tile")
                               : texelBuffer(res.jitter, &noJitter, 1, 4, "the jitter tile");

  // Rectilinear axes' coordinates (in S, which is lattice space for them).
  std::vector<float> coords;
  glm::ivec4 coordStart(0);
  if (grid.rectilinear)
    for (int ax = 0; ax < 3; ++ax) {
      coordStart[ax] = int(coords.size());
      for (double c : grid.coords[size_t(ax)]) coords.push_back(float(c));
    }
  if (coords.empty()) coords.push_back(0.0f);
  coordStart.w = a.jitterTile;
  Buffer& coordBuf = texelBuffer(res.coords, coords.data(), coords.size(), 4, "the lattice's coordinates");

  // preint:N: the (front, back) table for one step, built from the table the
  // shader reads (tf_table too), over the data's range; its step length is
  // the step's with correction=on, the opacity unit's without.
  const double preintLength = a.correction ? st.stepLength : st.opacityUnit;
  std::vector<glm::vec4> preint(1, glm::vec4(0.0f));
  const bool preintegrated = a.step == Step::Fixed && a.integration == Integration::PreIntegrated;
  const double pHi = sMax > sMin ? sMax : sMin + 1.0;
  if (preintegrated) {
    const int N = a.preintSize;
    preint.assign(size_t(N) * N, glm::vec4(0.0f));
    const TransferFunction tf(tfSpec);
    parallelRanges(uint32_t(N) * N, [&](uint32_t begin, uint32_t end) {
      for (uint32_t i = begin; i < end; ++i) {
        const double sf = sMin + (pHi - sMin) * (i % N) / (N - 1), sb = sMin + (pHi - sMin) * (i / N) / (N - 1);
        const PieceLight l = segmentLight(tf, spec.optical_model.model, spec.optical_model.glow, sf, sb, preintLength);
        preint[i] = glm::vec4(glm::vec3(l.emitted), float(l.transmittance));
      }
    });
  }
  Buffer& preintBuf = texelBuffer(res.preint, preint.data(), preint.size(), sizeof(glm::vec4), "the pre-integration table");

  // Fixed riemann steps through a regular lattice skip bricks where the table
  // is zero (an image the same to the bit, every step counted); the ranges
  // are made with the volume's upload. Not where isosurfaces of the marched
  // field are crossed: every step is searched for them.
  const glm::vec2 empty = emptyRange(tfSpec, spec.optical_model);
  const bool crossesIsosurfaces = std::any_of(objects.isosurfaces.begin(), objects.isosurfaces.end(),
                                              [&](const IsosurfaceField& f) { return gpu::crossedInVolume(f, volumes); });
  const bool skipEmpty = skipEmptySpace_ && a.step == Step::Fixed && a.integration == Integration::Riemann &&
                         !grid.rectilinear && !crossesIsosurfaces &&
                         (empty.x > -std::numeric_limits<float>::infinity() || empty.y < std::numeric_limits<float>::infinity());
  const glm::ivec3 brickCount((grid.dims[0] - 2) / kBrickCells + 1, (grid.dims[1] - 2) / kBrickCells + 1,
                              (grid.dims[2] - 2) / kBrickCells + 1);
  if (skipEmpty && (st.volumeUploaded || res.brickCount != brickCount)) {
    const std::vector<glm::vec2> ranges = brickRanges(vol, brickCount, st.volume, sMin, sMax);
    texelBuffer(res.bricks, ranges.data(), ranges.size(), sizeof(glm::vec2), "the bricks' ranges");
    res.brickCount = brickCount;
  }
  const glm::vec2 noBricks(0.0f);
  Buffer& brickBuf = skipEmpty ? res.bricks : texelBuffer(res.bricks, &noBricks, 1, sizeof(glm::vec2), "the bricks' ranges");
  if (!skipEmpty) res.brickCount = glm::ivec3(0);

  // The frame's parameters.
  FrameBlock fb{};
  fb.eye = glm::vec4(glm::vec3(sFromWorld * glm::dvec4(camera.eye(), 1.0)), 0.0f);
  fb.camU = glm::vec4(glm::vec3(sLinear * camera.u()), 0.0f);
  fb.camV = glm::vec4(glm::vec3(sLinear * camera.v()), 0.0f);
  fb.camW = glm::vec4(glm::vec3(sLinear * camera.w()), 0.0f);
  fb.window = glm::vec4(float(spec.view.left), float(spec.view.right), float(spec.view.bottom), float(spec.view.top));
  const double ox = camera.sampleOffset(), oy = camera.bottomLeftOrigin() ? 1.0 - ox : ox;
  fb.viewport = glm::vec4(float(W), float(H), float(ox), float(oy));
  fb.depthRange = glm::vec4(float(spec.view.near), float(spec.view.far), float(spec.view.view_plane_distance), 0.0f);
  for (int ax = 0; ax < 3; ++ax) {
    const auto& c = grid.coords[size_t(ax)];
    fb.boxLo[ax] = grid.rectilinear ? float(c.front()) : 0.0f;
    fb.boxHi[ax] = grid.rectilinear ? float(c.back()) : float(c.size() - 1);
    fb.dims[ax] = grid.dims[size_t(ax)];
  }
  fb.dims.w = n;
  fb.coordStart = coordStart;
  fb.decode = glm::vec4(decode.x, decode.y, float(tfSpec.points.front().s),
                        n > 1 ? float((tfSpec.points.back().s - tfSpec.points.front().s) / (n - 1)) : 1.0f);
  fb.march = glm::vec4(float(st.stepLength), float(st.opacityUnit), float(a.earlyTermination), float(preintLength));
  fb.empty = glm::vec4(empty.x, empty.y, 0.0f, 0.0f);
  fb.preint = glm::vec4(float(sMin), float(pHi), float(a.preintSize), 0.0f);
  fb.loopProbe = glm::ivec4(2, 0, 0, 0);
  fb.bricks = glm::ivec4(brickCount, kBrickCells);
  // Lighting works in the world: a gradient in S goes there by the
  // transpose of dS/dworld, an offset in S by its inverse.
  const bool shaded = gridShaded(spec, vol.grid);
  const glm::dmat3 gradToWorld = glm::transpose(sLinear), worldFromS = glm::inverse(sLinear);
  fb.gradX = glm::vec4(glm::vec3(gradToWorld[0]), 0.0f);
  fb.gradY = glm::vec4(glm::vec3(gradToWorld[1]), 0.0f);
  fb.gradZ = glm::vec4(glm::vec3(gradToWorld[2]), 0.0f);
  fb.posX = glm::vec4(glm::vec3(worldFromS[0]), 0.0f);
  fb.posY = glm::vec4(glm::vec3(worldFromS[1]), 0.0f);
  fb.posZ = glm::vec4(glm::vec3(worldFromS[2]), 0.0f);
  fb.shade = glm::vec4(float(spec.lighting.gradient_floor), 0.0f, 0.0f, 0.0f);
  const std::vector<glm::vec4> lighting =
      shaded || gpu::objectsLit(objects) ? gpu::lightingTexels(illuminationOf(spec.lighting, camera.w()), camera.eye()) : std::vector<glm::vec4>(1, glm::vec4(0.0f));
  Buffer& lightingBuf = texelBuffer(res.lighting, lighting.data(), lighting.size(), sizeof(glm::vec4), "the lighting");
  Buffer frameBuf(ctx, sizeof(FrameBlock), vk::BufferUsageFlagBits::eUniformBuffer, true);
  std::memcpy(frameBuf.mapped, &fb, sizeof fb);
  Buffer counterBuf(ctx, sizeof(Counters), vk::BufferUsageFlagBits::eStorageBuffer, true);
  *counterBuf.data<Counters>() = Counters{0, 0, 0, 0};

  const SpecConstants sc{a.step == Step::Cells,
                         a.origin == Origin::ViewPlanes,
                         jittered,
                         int32_t(a.integration),
                         a.opacity == OpacityModel::Linear,
                         a.correction,
                         int32_t(a.filter),
                         grid.rectilinear,
                         camera.perspective(),
                         int32_t(spec.optical_model.model),
                         int32_t(spec.optical_model.glow),
                         a.tfTable > 0,
                         a.earlyTermination > 0,
                         inBuffer,
                         skipEmpty,
                         int32_t(a.gradient),
                         shaded && a.shading == ShadingRate::PerVoxel,
                         !objects.empty() && a.surfaceStep == SurfaceStep::LastSample,
                         !objects.empty(),
                         shaded};
  const Pipeline& pipe = pipelineFor(&sc, sizeof sc);

  // With objects the meshes are rasterized into the framebuffer first.
  const bool withObjects = sc.objects;
  const vk::Format fbFormat = vk::Format::eR32G32B32A32Sfloat;
  gpu::Framebuffer framebuffer(ctx, camera, fbFormat,
                               withObjects ? vk::ImageUsageFlagBits::eStorage | vk::ImageUsageFlagBits::eColorAttachment
                                           : vk::ImageUsageFlagBits::eStorage,
                               withObjects ? vk::FormatFeatureFlagBits::eStorageImage | vk::FormatFeatureFlagBits::eColorAttachment
                                           : vk::FormatFeatureFlagBits::eStorageImage,
                               access_, res.pixels);
  framebuffer.writeBackground(spec.background);

  std::vector<vk::DescriptorPoolSize> poolSizes;
  for (vk::DescriptorType type : kBindingTypes) {
    auto same = std::find_if(poolSizes.begin(), poolSizes.end(), [type](const auto& p) { return p.type == type; });
    if (same == poolSizes.end()) poolSizes.emplace_back(type, 1);
    else ++same->descriptorCount;
  }
  vk::raii::DescriptorPool pool(dev, vk::DescriptorPoolCreateInfo(vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, 1, poolSizes));
  vk::raii::DescriptorSets sets(dev, vk::DescriptorSetAllocateInfo(*pool, *pipe.setLayout));
  const auto view = [&dev](const Buffer& b, vk::Format f) {
    return vk::raii::BufferView(dev, vk::BufferViewCreateInfo({}, *b.buffer, f, 0, VK_WHOLE_SIZE));
  };
  const vk::raii::BufferView tfView = view(tfBuf, vk::Format::eR32G32B32A32Sfloat),
                             jitterView = view(jitterBuf, vk::Format::eR32Sfloat),
                             coordView = view(coordBuf, vk::Format::eR32Sfloat),
                             preintView = view(preintBuf, vk::Format::eR32G32B32A32Sfloat),
                             brickView = view(brickBuf, vk::Format::eR32G32Sfloat),
                             lightingView = view(lightingBuf, vk::Format::eR32G32B32A32Sfloat);
  const vk::DescriptorImageInfo volumeInfo(hardware ? *res.linear : *res.nearest, *res.lattice.imageView(),
                                           vk::ImageLayout::eShaderReadOnlyOptimal);
  const vk::DescriptorImageInfo imageInfo({}, *framebuffer.view(), vk::ImageLayout::eGeneral);
  const vk::DescriptorBufferInfo frameInfo(*frameBuf.buffer, 0, VK_WHOLE_SIZE), counterInfo(*counterBuf.buffer, 0, VK_WHOLE_SIZE);
  const vk::BufferView latticeHandle = res.lattice.bufferView();
  const vk::BufferView tfViewHandle = *tfView, jitterViewHandle = *jitterView, coordViewHandle = *coordView,
                       preintViewHandle = *preintView, brickViewHandle = *brickView, lightingViewHandle = *lightingView;
  const vk::DescriptorSet set = *sets[0];
  dev.updateDescriptorSets(
      {vk::WriteDescriptorSet(set, 0, 0, 1, kBindingTypes[0], &volumeInfo),
       vk::WriteDescriptorSet(set, 1, 0, 1, kBindingTypes[1], &imageInfo),
       vk::WriteDescriptorSet(set, 2, 0, 1, kBindingTypes[2], nullptr, nullptr, &tfViewHandle),
       vk::WriteDescriptorSet(set, 3, 0, 1, kBindingTypes[3], nullptr, nullptr, &jitterViewHandle),
       vk::WriteDescriptorSet(set, 4, 0, 1, kBindingTypes[4], nullptr, nullptr, &coordViewHandle),
       vk::WriteDescriptorSet(set, 5, 0, 1, kBindingTypes[5], nullptr, &frameInfo),
       vk::WriteDescriptorSet(set, 6, 0, 1, kBindingTypes[6], nullptr, &counterInfo),
       vk::WriteDescriptorSet(set, 7, 0, 1, kBindingTypes[7], nullptr, nullptr, &preintViewHandle),
       vk::WriteDescriptorSet(set, 8, 0, 1, kBindingTypes[8], nullptr, nullptr, &latticeHandle),
       vk::WriteDescriptorSet(set, 9, 0, 1, kBindingTypes[9], nullptr, nullptr, &brickViewHandle),
       vk::WriteDescriptorSet(set, 10, 0, 1, kBindingTypes[10], nullptr, nullptr, &lightingViewHandle)},
      {});
  std::optional<gpu::ObjectPass> objectPass;
  if (withObjects) {
    if (!opaqueMesh_) {
      const vk::raii::PipelineCache cache(dev, vk::PipelineCacheCreateInfo());
      opaqueMesh_ = std::make_unique<gpu::OpaqueMeshPipeline>(ctx, cache, fbFormat);
    }
    objectPass.emplace(ctx, *opaqueMesh_, *pipe.objectsSetLayout, camera, objects, volumes, lightingBuf, framebuffer.view());
  }
  st.deviceBytes = (objectPass ? objectPass->bytes() : 0) + res.lattice.bytes() + tfBuf.size + jitterBuf.size + coordBuf.size + preintBuf.size + brickBuf.size +
                   lightingBuf.size + frameBuf.size +
                   counterBuf.size + framebuffer.bytes();

  const bool timestamps = ctx.limits().timestampComputeAndGraphics;
  vk::raii::QueryPool queryPool(dev, vk::QueryPoolCreateInfo({}, vk::QueryType::eTimestamp, 4));
  st.setupMs = msSince(setupStart);

  const auto marchStart = Clock::now();
  ctx.submitAndWait([&](const vk::raii::CommandBuffer& cb) {
    cb.resetQueryPool(*queryPool, 0, 4);
    if (objectPass) {
      // The meshes, then the framebuffer and the hit image to the march.
      framebuffer.recordUpload(cb, vk::ImageLayout::eColorAttachmentOptimal, vk::PipelineStageFlagBits::eColorAttachmentOutput,
                               vk::AccessFlagBits::eColorAttachmentRead | vk::AccessFlagBits::eColorAttachmentWrite);
      objectPass->record(cb);
      const vk::MemoryBarrier hits(vk::AccessFlagBits::eColorAttachmentWrite, vk::AccessFlagBits::eShaderRead);
      const vk::ImageMemoryBarrier colour(vk::AccessFlagBits::eColorAttachmentWrite,
                                          vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite,
                                          vk::ImageLayout::eColorAttachmentOptimal, vk::ImageLayout::eGeneral,
                                          VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, *framebuffer.image(),
                                          vk::ImageSubresourceRange(vk::ImageAspectFlagBits::eColor, 0, 1, 0, 1));
      cb.pipelineBarrier(vk::PipelineStageFlagBits::eColorAttachmentOutput, vk::PipelineStageFlagBits::eComputeShader, {},
                         hits, {}, colour);
    } else {
      framebuffer.recordUpload(cb, vk::ImageLayout::eGeneral, vk::PipelineStageFlagBits::eComputeShader,
                               vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite);
    }
    cb.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, 0);
    cb.bindPipeline(vk::PipelineBindPoint::eCompute, *pipe.pipeline);
    cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *pipe.layout, 0, {set}, {});
    if (objectPass) cb.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *pipe.layout, 1, {objectPass->rendererSet()}, {});
    cb.dispatch((uint32_t(W) + 7) / 8, (uint32_t(H) + 7) / 8, 1);
    cb.writeTimestamp(vk::PipelineStageFlagBits::eComputeShader, *queryPool, 1);
    cb.writeTimestamp(vk::PipelineStageFlagBits::eTopOfPipe, *queryPool, 2);
    framebuffer.recordDownload(cb, vk::ImageLayout::eGeneral, vk::PipelineStageFlagBits::eComputeShader,
                               vk::AccessFlagBits::eShaderWrite);
    const vk::MemoryBarrier counted(vk::AccessFlagBits::eShaderWrite, vk::AccessFlagBits::eHostRead);
    cb.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {}, counted, {}, {});
    cb.writeTimestamp(vk::PipelineStageFlagBits::eTransfer, *queryPool, 3);
  });
  const double gpuMs = msSince(marchStart);
  if (timestamps) {
    const double period = ctx.limits().timestampPeriod * 1e-6;  // ms per tick
    auto [res2, ticks] = queryPool.getResults<uint64_t>(0, 4, sizeof(uint64_t) * 4, sizeof(uint64_t),
                                                        vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
    (void)res2;
    st.marchMs = double(ticks[1] - ticks[0]) * period;
    st.readbackMs = double(ticks[3] - ticks[2]) * period;
  } else {
    st.marchMs = gpuMs;
  }
  const auto readStart = Clock::now();
  result.image = framebuffer.readBack();
  st.readbackMs += msSince(readStart);
  st.samples = counterBuf.data<Counters>()->samples;
  st.cells = counterBuf.data<Counters>()->cells;
  st.samplesSkipped = counterBuf.data<Counters>()->skipped;
  if (const uint32_t cut = counterBuf.data<Counters>()->cutShort)
    throw InputError(src, "/renderer/approximations",
                     std::to_string(cut) + " of the frame's " + std::to_string(st.rays) +
                         " rays need more loop iterations than " + deviceName() +
                         " runs in one shader invocation (llvmpipe ends them all after 65535 in total, gallivm's "
                         "LP_MAX_TGSI_LOOP_ITERATIONS), so they would come out short; " +
                         (a.step == Step::Cells ? "with step=cells each transfer-function point a ray crosses costs "
                                                  "several: choose a coarser tf_table (or the exact table)"
                                                : "choose a longer step or early_termination"));
  st.totalMs = msSince(start);
  return result;
}

std::vector<glm::vec4> transferTexels(const TransferFunctionSpec& tf) {
  const size_t n = tf.points.size();
  std::vector<glm::vec4> texels(2 * n);
  for (size_t i = 0; i < n; ++i) {
    const TransferPoint& p = tf.points[i];
    texels[i] = glm::vec4(glm::vec3(p.color), float(p.extinction));
    const double gap = i + 1 < n ? tf.points[i + 1].s - p.s : 0.0;
    texels[n + i] = glm::vec4(float(p.s), gap > 0 ? float(1.0 / gap) : 0.0f, 0.0f, 0.0f);
  }
  return texels;
}

std::string rendererAttribute(const Approximations& settings, const std::string& device, const std::string& version,
                              const RaymarchStats& stats) {
  nlohmann::json j;
  j["method"] = "raymarch";
  j["approximations"] = toJson(settings);
  j["resolved"] = {{"step_length", settings.step == Step::Fixed ? nlohmann::json(stats.stepLength) : nlohmann::json()},
                   {"voxel", stats.voxel},
                   {"opacity_unit", stats.opacityUnit},
                   {"volume", nameOf(stats.volume)},
                   {"transfer_function_points", stats.transferPoints}};
  j["device"] = device;
  j["version"] = version;
  j["lattice"] = stats.lattice;
  j["rays"] = stats.rays;
  j["samples"] = stats.samples;
  j["cells"] = stats.cells;
  return j.dump();
}

}  // namespace vkvr::raymarch
