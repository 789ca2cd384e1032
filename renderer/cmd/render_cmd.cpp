// vkvr render SPEC -o OUT.exr [--method exact|pt] [--threads N]
//                 [--width W --height H] [--png PREVIEW.png]
//                 [--approx key=value,...] [--device SELECTOR]   (pt only)
// Renders a generation spec. The method comes from --method, else from the
// spec's renderer.method; every method returns an image and its renderer
// header, and the writing (EXR with the resolved spec, optional PNG) is shared.
#include <unistd.h>

#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cmd/commands.h"
#include "exact/exact_integrator.h"
#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "vk/approximations.h"
#include "vk/pt_renderer.h"

namespace vkvr::cmd {
namespace {

struct RenderOptions {
  std::string spec, out, method, png;
  std::string approx, device;  // pt: approximation overrides, Vulkan device
  int threads = 0;
  std::optional<int> width, height;
};

struct Rendered {
  ImageRGBA image;
  nlohmann::json renderer;  // the vkvr.renderer header: method and settings (never the thread count)
  std::string summary;      // one line for stdout
};

Rendered renderExactMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderOptions& o) {
  ExactOptions options;
  options.threads = o.threads;
  options.progress = ::isatty(2) == 1;
  ExactStats stats;
  Rendered r;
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
              std::to_string(stats.clearBricks) + " clear bricks skipped, " +
              std::to_string(stats.seconds) + " s";
  return r;
}

Rendered renderPtMethod(const Spec& spec, const std::vector<Volume>& volumes, const RenderOptions& o) {
  const pt::Approximations settings = pt::parseApproximations(spec.renderer.approximations, o.spec);
  pt::PtRenderer renderer(o.device);
  const pt::PtResult result = renderer.render(spec, volumes, settings);
  const pt::PtStats& s = result.stats;
  Rendered r;
  r.image = result.image;
  r.renderer = nlohmann::json::parse(pt::rendererAttribute(settings, renderer.deviceName(), VKVR_VERSION, s));
  r.summary = std::to_string(s.tets) + " tets on " + renderer.deviceName() + ": sort " + std::to_string(s.sortMs) +
              " ms, classify " + std::to_string(s.classifyMs) + " ms, rasterize " + std::to_string(s.rasterMs) +
              " ms, read-back " + std::to_string(s.readbackMs) + " ms" +
              (s.cyclesBroken ? ", " + std::to_string(s.cyclesBroken) + " visibility cycles broken" : "");
  return r;
}

// The one place that picks the renderer.
Rendered renderWithMethod(const std::string& method, const Spec& spec, const std::vector<Volume>& volumes,
                          const RenderOptions& o) {
  if (method == "exact") return renderExactMethod(spec, volumes, o);
  if (method == "pt") return renderPtMethod(spec, volumes, o);
  throw InputError(o.spec, "--method", "unknown or unavailable method '" + method + "' (expected exact or pt)");
}

void run(const RenderOptions& o) {
  Spec spec = loadSpec(o.spec);
  if (o.width) spec.image.width = *o.width;
  if (o.height) spec.image.height = *o.height;
  if (int64_t(spec.image.width) * spec.image.height > spec.limits.max_pixels)
    throw InputError("", "--width/--height", "more pixels than limits.max_pixels allows");
  spec.renderer.method = o.method.empty() ? spec.renderer.method : o.method;
  // --approx overrides the spec's settings key by key; the EXR's spec records the result.
  const auto overrides = pt::splitApproximationList(o.approx);
  pt::parseApproximations(overrides, "--approx");  // errors name the command line, not the spec
  for (const auto& [key, value] : overrides) spec.renderer.approximations[key] = value;
  if (spec.renderer.method == "pt") pt::parseApproximations(spec.renderer.approximations, o.spec);  // fail before loading
  checkWritable(o.out);
  if (!o.png.empty()) checkWritable(o.png);

  const std::vector<Volume> volumes = loadVolumes(spec);
  const Rendered r = renderWithMethod(spec.renderer.method, spec, volumes, o);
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
  cmd->add_option("--method", o->method, "exact | pt (default: the spec's renderer.method)")
      ->check(CLI::IsMember({"exact", "pt"}));
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--width", o->width, "Override image.width")->check(CLI::PositiveNumber);
  cmd->add_option("--height", o->height, "Override image.height")->check(CLI::PositiveNumber);
  cmd->add_option("--png", o->png, "Also write an 8-bit PNG preview (clamped; never compared)");
  cmd->add_option("--approx", o->approx,
                  "pt: approximation settings key=value,... (override the spec's renderer.approximations):\n" +
                      pt::approximationHelp());
  cmd->add_option("--device", o->device, "pt: Vulkan device (index or name substring; see vkvr devices)");
  cmd->callback([o] { run(*o); });
}

}  // namespace vkvr::cmd
