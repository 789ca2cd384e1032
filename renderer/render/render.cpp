#include "render/render.h"

#include <cstdio>

#include "exact/exact_integrator.h"
#include "spec/render_method.h"
#include "util/error.h"
#include "vk/context.h"
#include "vk/pipeline_cache.h"
#include "vk/pt/approximations.h"
#include "vk/pt/pt_renderer.h"
#include "vk/raymarch/approximations.h"
#include "vk/raymarch/raymarch_renderer.h"

namespace vkvr {
namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

RenderResult renderExactMethod(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                               const RenderRequest& request) {
  ExactOptions options;
  options.threads = request.threads.value_or(0);
  options.progress = request.progress;
  ExactStats stats;
  RenderResult r;
  r.image = renderExact(spec, volumes, objects, options, &stats);
  r.renderer = {{"method", "exact"},
                {"version", VKVR_VERSION},
                {"integration",
                 "closed-form piece integrals, split at every transfer-function breakpoint; trilinear cells cut "
                 "at every breakpoint root of their cubic, pieces by Gauss-Legendre rules on parts of optical "
                 "depth <= 1 (about 1e-12 relative)"},
                {"shading",
                 "constant factors (linear tets, directional lights) folded into the closed forms; varying ones "
                 "(point lights, trilinear gradients) by adaptive Gauss-Legendre (16 against 8 nodes) to 1e-11 of "
                 "each part, cut where the lighting is not smooth"},
                {"objects", "exact watertight ray-triangle hits; isosurfaces crossed exactly per ray"},
                {"samples_per_pixel", spec.image.samples_per_pixel}};
  r.summary = std::to_string(stats.rays) + " rays, " + std::to_string(stats.steps) + " tet steps (" +
              std::to_string(stats.degenerateSteps) + " in a face plane), " + std::to_string(stats.latticeCells) +
              " lattice cells (" + std::to_string(stats.clearCells) + " clear, stepped over) and " +
              std::to_string(stats.clearBricks) + " clear bricks skipped, " + std::to_string(stats.seconds) + " s";
  return r;
}

// The Vulkan renderers' start-up, for details.
std::string vulkanStartUp(const gpu::Context& context, const std::string& device) {
  return format("Vulkan start-up: instance %.1f ms, device %.1f ms (%s)\n", context.instanceMs(), context.deviceMs(),
                device.c_str());
}

// A PT frame's stages, for details.
std::string ptStages(const pt::PtStats& s) {
  return format("%.1f ms: pipeline creation %.1f (beside the sort and setup; waited for %.1f), sort %.1f, setup %.1f, "
                "classify %.1f, rasterize %.1f, read-back %.1f",
                s.totalMs, s.pipelineMs, s.pipelineWaitMs, s.sortMs, s.setupMs, s.classifyMs, s.rasterMs, s.readbackMs);
}

RenderResult renderPtMethod(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                            const RenderRequest& request) {
  const pt::Approximations settings = pt::parseApproximations(spec.renderer.approximations, spec.source.string());
  pt::PtRenderer renderer(request.device);
  const pt::PtResult result = renderer.render(spec, volumes, objects, settings);
  const pt::PtStats& s = result.stats;
  RenderResult r;
  if (request.verbose) {
    // The same frame again shows the steady state: the driver compiles a
    // pipeline's shaders at its first dispatch and draw (lavapipe), inside the
    // first classify and rasterize.
    const pt::PtStats warm = renderer.render(spec, volumes, objects, settings).stats;
    const gpu::PipelineCache& cache = renderer.pipelineCache();
    r.details = vulkanStartUp(renderer.context(), renderer.deviceName()) + "pipeline cache: " +
                (cache.file().empty() ? "none" : cache.file().string()) +
                (cache.rejected().empty() ? ", read" : " not read (" + cache.rejected() + ")") +
                format(", now %zu bytes of driver data\n", cache.storedBytes()) + "first frame " + ptStages(s) +
                "\nsteady frame (the same frame again) " + ptStages(warm) + "\n" +
                format("shader compilation at the first dispatch and draw: about %.1f ms (first classify and "
                       "rasterize - steady ones)\n",
                       s.classifyMs + s.rasterMs - warm.classifyMs - warm.rasterMs);
  }
  r.image = result.image;
  r.renderer = nlohmann::json::parse(pt::rendererAttribute(settings, renderer.deviceName(), VKVR_VERSION, s));
  r.summary = std::to_string(s.tets) + " tets on " + renderer.deviceName() + ": sort " + std::to_string(s.sortMs) +
              " ms, classify " + std::to_string(s.classifyMs) + " ms, rasterize " + std::to_string(s.rasterMs) +
              " ms, read-back " + std::to_string(s.readbackMs) + " ms" +
              (s.cyclesBroken ? ", " + std::to_string(s.cyclesBroken) + " visibility cycles broken" : "");
  return r;
}

// A ray-marcher frame's stages, for details.
std::string raymarchStages(const raymarch::RaymarchStats& s) {
  return format("%.1f ms: setup %.1f, upload %.1f%s, march %.1f, read-back %.1f", s.totalMs, s.setupMs, s.uploadMs,
                s.volumeUploaded ? "" : " (the 3-D image kept)", s.marchMs, s.readbackMs);
}

RenderResult renderRaymarchMethod(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                                  const RenderRequest& request) {
  const raymarch::Approximations settings = raymarch::parseApproximations(spec.renderer.approximations, spec.source.string());
  raymarch::RaymarchRenderer renderer(request.device);
  const raymarch::RaymarchResult result = renderer.render(spec, volumes, objects, settings);
  const raymarch::RaymarchStats& s = result.stats;
  RenderResult r;
  if (request.verbose) {
    // The same frame again: the 3-D image and the pipeline are kept, as in an interactive session.
    const raymarch::RaymarchStats warm = renderer.render(spec, volumes, objects, settings).stats;
    r.details = vulkanStartUp(renderer.context(), renderer.deviceName()) + "first frame " + raymarchStages(s) +
                "\nsteady frame (the same frame again) " + raymarchStages(warm) + "\n";
  }
  r.image = result.image;
  r.renderer = nlohmann::json::parse(raymarch::rendererAttribute(settings, renderer.deviceName(), VKVR_VERSION, s));
  r.summary = std::to_string(s.lattice[0]) + " x " + std::to_string(s.lattice[1]) + " x " + std::to_string(s.lattice[2]) +
              " lattice on " + renderer.deviceName() + ": " +
              (settings.step == raymarch::Step::Cells ? std::to_string(s.cells) + " cell segments"
                                                      : std::to_string(s.samples) + " samples") +
              ", upload " + std::to_string(s.uploadMs) + " ms, march " + std::to_string(s.marchMs) + " ms, read-back " +
              std::to_string(s.readbackMs) + " ms";
  return r;
}

using Renderer = RenderResult (*)(const Spec&, const std::vector<Volume>&, const SceneObjects&, const RenderRequest&);

// The renderer of each method of spec/render_method.h, by name
// (tests/render checks that the two name the same methods).
const std::map<std::string, Renderer> kRenderers = {{"exact", renderExactMethod},
                                                      {"pt", renderPtMethod},
                                                      {"raymarch", renderRaymarchMethod}};

// Checks approximation settings with the parser of the method that reads them
// (pt's where the method reads none: refuseWhatTheMethodIgnores has refused them).
void checkApproximations(const std::string& method, const std::map<std::string, std::string>& settings,
                         const std::string& source) {
  if (method == "raymarch") raymarch::parseApproximations(settings, source);
  else pt::parseApproximations(settings, source);
}

// An option the chosen method would not read is an error naming both and
// what to use instead.
void refuseWhatTheMethodIgnores(const Spec& spec, const RenderRequest& request) {
  const RenderMethod& method = *findRenderMethod(spec.renderer.method);
  const RenderRequest::Names& n = request.names;
  const std::string chosen = request.method.empty() ? "method " + spec.renderer.method +
                                                          " (the spec's renderer.method; exact where the spec "
                                                          "does not say)"
                                                    : n.method + " " + request.method;
  struct Given {
    const std::string& option;
    bool given;
    bool RenderMethod::*applies;
  };
  for (const Given& g : {Given{n.approximations, !request.approximations.empty(), &RenderMethod::approximations},
                         Given{n.device, !request.device.empty(), &RenderMethod::device},
                         Given{n.threads, request.threads.has_value(), &RenderMethod::threads}}) {
    if (!g.given || method.*g.applies) continue;
    const std::string instead = methodsWith(g.applies, n.method + " ");
    throw InputError("", g.option,
                     "applies to " + instead + ", and this render is " + chosen + "; " +
                         (request.method.empty() ? "add " + instead : "drop " + g.option + ", or use " + instead));
  }
  // The spec parser refuses approximations its own method ignores; the request can still pick such a method.
  if (!spec.renderer.approximations.empty() && !method.approximations)
    throw InputError(spec.source.string(), "/renderer/approximations",
                     "apply to " + methodsWith(&RenderMethod::approximations, "method ") + ", and " + n.method + " " +
                         request.method + " would ignore them; drop " + n.method + " " + request.method +
                         ", or remove them from the spec");
}

}  // namespace

Spec resolveRenderSpec(Spec spec, const RenderRequest& request) {
  if (request.width) spec.image.width = *request.width;
  if (request.height) spec.image.height = *request.height;
  if (spec.image.width < 1 || spec.image.height < 1)
    throw InputError("", "--width/--height", "expected a positive image size");
  if (int64_t(spec.image.width) * spec.image.height > spec.limits.max_pixels)
    throw InputError("", "--width/--height", "more pixels than limits.max_pixels allows");
  if (!request.method.empty()) spec.renderer.method = request.method;
  if (!findRenderMethod(spec.renderer.method))
    throw InputError(request.method.empty() ? spec.source.string() : "",
                     request.method.empty() ? "/renderer/method" : request.names.method,
                     "unknown method '" + spec.renderer.method + "' (expected one of " + methodNames() + ")");
  refuseWhatTheMethodIgnores(spec, request);
  // The overrides are checked on their own first, so that errors name them
  // rather than the spec; the image's spec records the merged settings.
  checkApproximations(spec.renderer.method, request.approximations, request.names.approximations);
  for (const auto& [key, value] : request.approximations) spec.renderer.approximations[key] = value;
  if (findRenderMethod(spec.renderer.method)->approximations)
    checkApproximations(spec.renderer.method, spec.renderer.approximations, spec.source.string());
  return spec;
}

std::map<std::string, std::string> splitApproximations(const std::string& method, const std::string& list) {
  return method == "raymarch" ? raymarch::splitApproximationList(list) : pt::splitApproximationList(list);
}

RenderResult renderSpec(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  const auto renderer = kRenderers.find(spec.renderer.method);
  if (renderer == kRenderers.end())
    throw InputError(spec.source.string(), "/renderer/method", "unknown method '" + spec.renderer.method + "'");
  const SceneObjects objects = loadObjects(spec, volumes);
  RenderResult r = renderer->second(spec, volumes, objects, request);
  for (const std::string& w : objects.warnings) r.warnings.push_back(spec.source.string() + ": " + w);
  return r;
}

std::map<std::string, std::string> renderAttributes(const Spec& spec, const RenderResult& result) {
  return {{kSpecAttribute, toJsonString(spec)}, {kRendererAttribute, result.renderer.dump()}};
}

}  // namespace vkvr
