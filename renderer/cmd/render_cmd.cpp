// vkvr render SPEC -o OUT.exr [--method exact|pt] [--threads N]   (exact)
//                 [--width W --height H] [--png PREVIEW.png] [--verbose]
//                 [--approx key=value,...] [--device SELECTOR]   (pt)
// Renders a generation spec. The method comes from --method, else from the
// spec's renderer.method; an option the method does not take is an error
// (spec/render_method.h), never ignored. Every method returns an image and its
// renderer header, and the writing (EXR with the resolved spec, optional PNG)
// is shared.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cmd/commands.h"
#include "exact/exact_integrator.h"
#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/render_method.h"
#include "spec/spec.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "vk/approximations.h"
#include "vk/context.h"
#include "vk/pipeline_cache.h"
#include "vk/pt_renderer.h"

namespace vkvr::cmd {
namespace {

struct RenderOptions {
  std::string spec, out, method, png;
  std::string approx, device;  // pt: approximation overrides, Vulkan device
  std::optional<int> threads;  // exact
  std::optional<int> width, height;
  bool verbose = false;
};

struct Rendered {
  ImageRGBA image;
  nlohmann::json renderer;  // the vkvr.renderer header: method and settings (never the thread count)
  std::string summary;      // one line for stdout
  std::string details;      // --verbose: the start-up parts, first frame and steady state
};

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

Rendered renderExactMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderOptions& o) {
  ExactOptions options;
  options.threads = o.threads.value_or(0);
  options.progress = ::isatty(2) == 1;
  ExactStats stats;
  Rendered r;
  r.image = renderExact(spec, volumes, options, &stats);
  r.renderer = {{"method", "exact"},
                {"version", VKVR_VERSION},
                {"integration", "closed-form piece integrals, split at every transfer-function breakpoint"},
                {"samples_per_pixel", spec.image.samples_per_pixel}};
  r.summary = std::to_string(stats.rays) + " rays, " + std::to_string(stats.steps) + " tet steps (" +
              std::to_string(stats.degenerateSteps) + " in a face plane), " + std::to_string(stats.seconds) + " s";
  return r;
}

// A PT frame's stages, for --verbose.
std::string ptStages(const pt::PtStats& s) {
  return format("%.1f ms: pipeline creation %.1f (beside the sort and setup; waited for %.1f), sort %.1f, setup %.1f, "
                "classify %.1f, rasterize %.1f, read-back %.1f",
                s.totalMs, s.pipelineMs, s.pipelineWaitMs, s.sortMs, s.setupMs, s.classifyMs, s.rasterMs, s.readbackMs);
}

Rendered renderPtMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderOptions& o) {
  const pt::Approximations settings = pt::parseApproximations(spec.renderer.approximations, o.spec);
  pt::PtRenderer renderer(o.device);
  const pt::PtResult result = renderer.render(spec, volumes, settings);
  const pt::PtStats& s = result.stats;
  Rendered r;
  if (o.verbose) {
    // The same frame again shows the steady state: the driver compiles a
    // pipeline's shaders at its first dispatch and draw (lavapipe), inside the
    // first classify and rasterize.
    const pt::PtStats warm = renderer.render(spec, volumes, settings).stats;
    const pt::PipelineCache& cache = renderer.pipelineCache();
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

// The one place that picks the renderer (render_method.h lists the methods).
Rendered renderWithMethod(const std::string& method, const Spec& spec, const std::vector<Volume>& volumes,
                          const RenderOptions& o) {
  if (method == "exact") return renderExactMethod(spec, volumes, o);
  if (method == "pt") return renderPtMethod(spec, volumes, o);
  throw InputError(o.spec, "--method", "unknown or unavailable method '" + method + "'");
}

// An option the chosen method would not read is an error naming both and
// what to use instead.
void refuseWhatTheMethodIgnores(const RenderOptions& o, const Spec& spec) {
  const RenderMethod& method = *findRenderMethod(spec.renderer.method);
  const std::string chosen = o.method.empty() ? "method " + spec.renderer.method +
                                                    " (the spec's renderer.method; exact where the spec does not say)"
                                              : "--method " + o.method;
  struct Given {
    const char* option;
    bool given;
    bool RenderMethod::*applies;
  };
  for (const Given& g : {Given{"--approx", !o.approx.empty(), &RenderMethod::approximations},
                         Given{"--device", !o.device.empty(), &RenderMethod::device},
                         Given{"--threads", o.threads.has_value(), &RenderMethod::threads}}) {
    if (!g.given || method.*g.applies) continue;
    const std::string instead = methodsWith(g.applies, "--method ");
    throw InputError("", g.option,
                     "applies to " + instead + ", and this render is " + chosen + "; " +
                         (o.method.empty() ? "add " + instead : "drop " + std::string(g.option) + ", or use " + instead));
  }
  // The spec parser refuses approximations its own method ignores; --method can still pick such a method.
  if (!spec.renderer.approximations.empty() && !method.approximations)
    throw InputError(o.spec, "/renderer/approximations",
                     "apply to " + methodsWith(&RenderMethod::approximations, "method ") + ", and --method " + o.method +
                         " would ignore them; drop --method " + o.method + ", or remove them from the spec");
}

void run(const RenderOptions& o) {
  const auto loadStart = Clock::now();
  Spec spec = loadSpec(o.spec);
  if (o.width) spec.image.width = *o.width;
  if (o.height) spec.image.height = *o.height;
  if (int64_t(spec.image.width) * spec.image.height > spec.limits.max_pixels)
    throw InputError("", "--width/--height", "more pixels than limits.max_pixels allows");
  spec.renderer.method = o.method.empty() ? spec.renderer.method : o.method;
  refuseWhatTheMethodIgnores(o, spec);
  // --approx overrides the spec's settings key by key; the EXR's spec records the result.
  const auto overrides = pt::splitApproximationList(o.approx);
  pt::parseApproximations(overrides, "--approx");  // errors name the command line, not the spec
  for (const auto& [key, value] : overrides) spec.renderer.approximations[key] = value;
  if (spec.renderer.method == "pt") pt::parseApproximations(spec.renderer.approximations, o.spec);  // fail before loading
  checkWritable(o.out);
  if (!o.png.empty()) checkWritable(o.png);

  const double specMs = msSince(loadStart);
  const auto meshStart = Clock::now();
  const std::vector<Volume> volumes = loadVolumes(spec);
  const double meshMs = msSince(meshStart);
  const Rendered r = renderWithMethod(spec.renderer.method, spec, volumes, o);
  if (o.verbose) {
    size_t tets = 0;
    for (const Volume& v : volumes) tets += v.mesh.tets.size();
    std::cout << format("load: spec %.1f ms, mesh %.1f ms (%zu tets)\n", specMs, meshMs, tets) << r.details;
  }
  writeExr(o.out, r.image, {{kSpecAttribute, toJsonString(spec)}, {kRendererAttribute, r.renderer.dump()}});
  if (!o.png.empty()) writePngPreview(o.png, r.image);
  std::cout << "wrote " << o.out << " (" << r.image.width << " x " << r.image.height << ", "
            << spec.renderer.method << "): " << r.summary << "\n";
}

}  // namespace

void registerRenderCommand(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand("render", "Render a generation spec to an EXR image");
  cmd->add_option("spec", o->spec, "Generation spec (JSON)")->required();
  cmd->add_option("-o,--output", o->out, "Output EXR (written atomically)")->required();
  std::vector<std::string> methods;
  std::string methodHelp = "(default: the spec's renderer.method):";
  for (const RenderMethod& m : renderMethods()) {
    methods.emplace_back(m.name);
    methodHelp += "\n  " + std::string(m.name) + ": " + std::string(m.what);
  }
  cmd->add_option("--method", o->method, methodHelp)->check(CLI::IsMember(methods));
  cmd->add_option("--threads", o->threads, "exact: worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--width", o->width, "Override image.width")->check(CLI::PositiveNumber);
  cmd->add_option("--height", o->height, "Override image.height")->check(CLI::PositiveNumber);
  cmd->add_option("--png", o->png, "Also write an 8-bit PNG preview (clamped; never compared)");
  cmd->add_option("--approx", o->approx,
                  "pt: approximation settings key=value,... (override the spec's renderer.approximations):\n" +
                      pt::approximationHelp());
  cmd->add_option("--device", o->device, "pt: Vulkan device (index or name substring; see vkvr devices)");
  cmd->add_flag("--verbose", o->verbose,
                "Also print the start-up parts (spec, mesh, Vulkan instance and device) and, for pt, the first "
                "frame's stages beside the steady state's (a second, warm frame)");
  cmd->callback([o] { run(*o); });
}

}  // namespace vkvr::cmd
