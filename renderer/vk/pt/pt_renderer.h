// The Shirley-Tuchman projected-tetrahedra renderer in Vulkan (headless).
// Named pipeline stages: visibility sort (CPU), classification (compute
// shader tet_project.comp: project, classify, thick vertex, triangles),
// rasterization (pt.vert + pt.frag: the segment integral per fragment,
// fixed-function back-to-front blending), read-back. docs/pt.md describes
// every approximation setting and what the exact defaults guarantee.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "vk/framebuffer_access.h"
#include "vk/pt/approximations.h"

namespace vkvr {
struct SceneObjects;  // mesh/objects.h
}

namespace vkvr::gpu {
class Context;
class PipelineCache;
std::filesystem::path defaultPipelineCacheFolder();  // vk/pipeline_cache.h
struct OpaqueMeshPipeline;  // vk/object_pass.h
}

namespace vkvr::pt {

struct PtStats {
  int64_t tets = 0;             // tetrahedra submitted
  int64_t cyclesBroken = 0;     // sort=mpvonc: visibility cycles found and broken
  int64_t clippedTets = 0;      // tets crossing the near plane, drawn clipped
  int64_t culledTets = 0;       // tets whose projection holds no sample point: not drawn
  int64_t simpleTets = 0;       // tets drawn by the simple-tet pipeline (pt_common.glsl's kSimpleTets)
  int64_t pipelineRuns = 0;     // runs of tets in visibility order that share a pipeline
  int64_t draws = 0;            // indirect draws: one per group of tets that share a pipeline (fewer than the runs)
  double sortMs = 0, classifyMs = 0, rasterMs = 0, readbackMs = 0, setupMs = 0, totalMs = 0;
  // Creating this frame's pipelines (about 0 where an earlier frame made
  // them), on a thread of its own while the sort and setup run, and how long
  // the frame then waited for them. The driver may also compile at a
  // pipeline's first draw or dispatch: that is in the first frame's
  // classifyMs and rasterMs.
  double pipelineMs = 0, pipelineWaitMs = 0;
  uint64_t deviceBytes = 0;     // Vulkan buffers and images the frame used (as allocated, kept for the next)
};

struct PtResult {
  ImageRGBA image;
  PtStats stats;
};

using gpu::FramebufferAccess;  // vk/framebuffer_access.h: how the host reaches the framebuffer

class PtRenderer {
 public:
  // device: as Context ("" = first usable, an index, or a name substring);
  // pipelineCacheFolder: where the pipeline cache lives (pipeline_cache.h;
  // empty: none).
  explicit PtRenderer(const std::string& device = "", FramebufferAccess access = FramebufferAccess::Auto,
                      const std::filesystem::path& pipelineCacheFolder = gpu::defaultPipelineCacheFolder());
  ~PtRenderer();

  // Renders the volumes and objects as the spec says, with the given
  // settings. Throws InputError for what this renderer cannot draw (naming
  // the spec key). Without objects: those of spec.objects (loadObjects).
  PtResult render(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                  const Approximations& settings);
  PtResult render(const Spec& spec, const std::vector<Volume>& volumes, const Approximations& settings);

  std::string deviceName() const;
  const gpu::Context& context() const { return *context_; }
  const gpu::PipelineCache& pipelineCache() const { return *pipelineCache_; }
  // The most transfer-function points the shaders take on this device (they
  // hold the table in a uniform buffer); render refuses more.
  size_t maxTransferFunctionPoints() const;

 private:
  std::unique_ptr<gpu::Context> context_;
  FramebufferAccess access_;
  std::unique_ptr<gpu::PipelineCache> pipelineCache_;
  struct Pipelines;  // compiled once per distinct setting (shader compilation dominates small frames)
  std::vector<std::unique_ptr<Pipelines>> pipelines_;
  // The per-tet, per-vertex and pixel buffers, kept from frame to frame and
  // replaced only by larger ones: a frame then writes into pages already
  // mapped (fresh ones cost a fault and zeroing each, some 3-5 % of a frame).
  struct Buffers;
  std::unique_ptr<Buffers> buffers_;
  const Pipelines& pipelinesFor(const void* specConstants, size_t size, int format, bool simple);
  std::unique_ptr<gpu::OpaqueMeshPipeline> opaqueMesh_;  // vk/object_pass.h, for specs with opaque meshes
};

// The kRendererAttribute JSON: method pt, the resolved settings, device,
// vkvr version, and the frame's statistics.
std::string rendererAttribute(const Approximations& settings, const std::string& device,
                              const std::string& version, const PtStats& stats);

}  // namespace vkvr::pt
