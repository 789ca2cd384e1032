#include "render/render.h"

#include "exact/exact_integrator.h"
#include "util/error.h"
#include "vk/approximations.h"
#include "vk/pt_renderer.h"

namespace vkvr {
namespace {

RenderResult renderExactMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  ExactOptions options;
  options.threads = request.threads;
  options.progress = request.progress;
  ExactStats stats;
  RenderResult r;
  r.image = renderExact(spec, volumes, options, &stats);
  r.renderer = {{"method", "exact"},
                {"version", VKVR_VERSION},
                {"integration", "closed-form piece integrals, split at every transfer-function breakpoint"},
                {"samples_per_pixel", spec.image.samples_per_pixel}};
  r.summary = std::to_string(stats.rays) + " rays, " + std::to_string(stats.steps) + " tet steps (" +
              std::to_string(stats.degenerateSteps) + " in a face plane), " + std::to_string(stats.seconds) + " s";
  return r;
}

RenderResult renderPtMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  const pt::Approximations settings = pt::parseApproximations(spec.renderer.approximations, spec.source.string());
  pt::PtRenderer renderer(request.device);
  const pt::PtResult result = renderer.render(spec, volumes, settings);
  const pt::PtStats& s = result.stats;
  RenderResult r;
  r.image = result.image;
  r.renderer = nlohmann::json::parse(pt::rendererAttribute(settings, renderer.deviceName(), VKVR_VERSION, s));
  r.summary = std::to_string(s.tets) + " tets on " + renderer.deviceName() + ": sort " + std::to_string(s.sortMs) +
              " ms, classify " + std::to_string(s.classifyMs) + " ms, rasterize " + std::to_string(s.rasterMs) +
              " ms, read-back " + std::to_string(s.readbackMs) + " ms" +
              (s.cyclesBroken ? ", " + std::to_string(s.cyclesBroken) + " visibility cycles broken" : "");
  return r;
}

using RenderMethod = RenderResult (*)(const Spec&, const std::vector<Volume>&, const RenderRequest&);

// Every method by its name in spec.renderer.method / --method.
const std::map<std::string, RenderMethod> kMethods = {{"exact", renderExactMethod}, {"pt", renderPtMethod}};

}  // namespace

std::string renderMethodNames() {
  std::string names;
  for (const auto& [name, method] : kMethods) names += (names.empty() ? "" : ", ") + name;
  return names;
}

namespace {
// spec.renderer.method's renderer; InputError at `where` for an unknown name.
RenderMethod findMethod(const Spec& spec, const std::string& where) {
  const auto method = kMethods.find(spec.renderer.method);
  if (method == kMethods.end())
    throw InputError(spec.source.string(), where,
                     "unknown method '" + spec.renderer.method + "' (expected one of " + renderMethodNames() + ")");
  return method->second;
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
  findMethod(spec, request.method.empty() ? "/renderer/method" : "method");
  // The overrides are checked on their own first, so that errors name them
  // rather than the spec; the image's spec records the merged settings.
  pt::parseApproximations(request.approximations, request.approximationsSource);
  for (const auto& [key, value] : request.approximations) spec.renderer.approximations[key] = value;
  if (spec.renderer.method == "pt") pt::parseApproximations(spec.renderer.approximations, spec.source.string());
  return spec;
}

RenderResult renderSpec(const Spec& spec, const std::vector<Volume>& volumes, const RenderRequest& request) {
  return findMethod(spec, "/renderer/method")(spec, volumes, request);
}

std::map<std::string, std::string> renderAttributes(const Spec& spec, const RenderResult& result) {
  return {{kSpecAttribute, toJsonString(spec)}, {kRendererAttribute, result.renderer.dump()}};
}

}  // namespace vkvr
