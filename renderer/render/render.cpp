#include "render/render.h"

#include <cstdio>

#include "exact/exact_integrator.h"
#include "spec/render_method.h"
#include "util/error.h"
#include "vk/pt/approximations.h"
#include "vk/context.h"
#include "vk/pipeline_cache.h"
#include "vk/pt/pt_renderer.h"

namespace vkvr {
namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

RenderResult renderExactMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  ExactOptions options;
  options.threads = request.threads.value_or(0);
  options.progress = request.progress;
  ExactStats stats;
  RenderResult r;
  r.image = renderExact(spec, volumes, options, &stats);
  r.renderer = {{"method", "exact"},
                {"version", VKVR_VERSION},
                {"integration",
                 "closed-form piece integrals, split at every transfer-function breakpoint; trilinear cells cut "
                 "at every breakpoint root of their cubic, pieces by Gauss-Legendre rules on parts of optical "
                 "depth <= 1 (about 1e-12 relative)"},
                {"samples_per_pixel", spec.image.samples_per_pixel}};
  r.summary = std::to_string(stats.rays) + " rays, " + std::to_string(stats.steps) + " tet steps (" +
              std::to_string(stats.degenerateSteps) + " in a face plane), " + std::to_string(stats.latticeCells) +
              " lattice cells (" + std::to_string(stats.clearCells) + " clear, stepped over) and " +
              std::to_string(stats.clearBricks) + " clear bricks skipped, " + std::to_string(stats.seconds) + " s";
  return r;
}

// A PT frame's stages, for details.
std::string ptStages(const pt::PtStats& s) {
  return format("%.1f ms: pipeline creation %.1f (beside the sort and setup; waited for %.1f), sort %.1f, setup %.1f, "
                "classify %.1f, rasterize %.1f, read-back %.1f",
                s.totalMs, s.pipelineMs, s.pipelineWaitMs, s.sortMs, s.setupMs, s.classifyMs, s.rasterMs, s.readbackMs);
}

RenderResult renderPtMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  const pt::Approximations settings = pt::parseApproximations(spec.renderer.approximations, spec.source.string());
  pt::PtRenderer renderer(request.device);
  const pt::PtResult result = renderer.render(spec, volumes, settings);
  const pt::PtStats& s = result.stats;
  RenderResult r;
  if (request.verbose) {
    // The same frame again shows the steady state: the driver compiles a
    // pipeline's shaders at its first dispatch and draw (lavapipe), inside the
    // first classify and rasterize.
    const pt::PtStats warm = renderer.render(spec, volumes, settings).stats;
    const gpu::PipelineCache& cache = renderer.pipelineCache();
    r.details = format("Vulkan start-up: instance %.1f ms, device %.1f ms (%s)\n", renderer.context().instanceMs(),
                       renderer.context().deviceMs(), renderer.deviceName().c_str()) +
                "pipeline cache: " + (cache.file().empty() ? "none" : cache.file().string()) +
                (cache.rejected().empty() ? ", read" : " not read (" + cache.rejected() + ")") +
                format(", now %zu bytes of driver data\n", cache.storedBytes()) +
                "first frame " + ptStages(s) + "\nsteady frame (the same frame again) " + ptStages(warm) + "\n" +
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

using Renderer = RenderResult (*)(const Spec&, const std::vector<Volume>&, const RenderRequest&);

// The renderer of each method of spec/render_method.h, by name
// (tests/render checks that the two name the same methods).
const std::map<std::string, Renderer> kRenderers = {{"exact", renderExactMethod}, {"pt", renderPtMethod}};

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
  pt::parseApproximations(request.approximations, request.names.approximations);
  for (const auto& [key, value] : request.approximations) spec.renderer.approximations[key] = value;
  if (spec.renderer.method == "pt") pt::parseApproximations(spec.renderer.approximations, spec.source.string());
  return spec;
}

RenderResult renderSpec(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  const auto renderer = kRenderers.find(spec.renderer.method);
  if (renderer == kRenderers.end())
    throw InputError(spec.source.string(), "/renderer/method", "unknown method '" + spec.renderer.method + "'");
  return renderer->second(spec, volumes, request);
}

std::map<std::string, std::string> renderAttributes(const Spec& spec, const RenderResult& result) {
  return {{kSpecAttribute, toJsonString(spec)}, {kRendererAttribute, result.renderer.dump()}};
}

}  // namespace vkvr
