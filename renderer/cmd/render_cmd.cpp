// vkvr render SPEC -o OUT.exr [--method exact|pt] [--threads N]
//                 [--width W --height H] [--png PREVIEW.png]
//                 [--approx key=value,...] [--device SELECTOR]   (pt only)
// Renders a generation spec. The method comes from --method, else from the
// spec's renderer.method; render/render.h picks the renderer, and the
// writing (EXR with the resolved spec, optional PNG) is shared.
#include <unistd.h>

#include <iostream>
#include <optional>
#include <string>

#include "cmd/commands.h"
#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "render/render.h"
#include "spec/spec.h"
#include "util/atomic_file.h"
#include "vk/approximations.h"

namespace vkvr::cmd {
namespace {

struct RenderOptions {
  std::string spec, out, method, png;
  std::string approx, device;  // pt: approximation overrides, Vulkan device
  int threads = 0;
  std::optional<int> width, height;
};

void run(const RenderOptions& o) {
  RenderRequest request;
  request.method = o.method;
  request.approximations = pt::splitApproximationList(o.approx);
  request.width = o.width;
  request.height = o.height;
  request.device = o.device;
  request.threads = o.threads;
  request.progress = ::isatty(2) == 1;
  const Spec spec = resolveRenderSpec(loadSpec(o.spec), request);  // fails before loading
  checkWritable(o.out);
  if (!o.png.empty()) checkWritable(o.png);

  const std::vector<Volume> volumes = loadVolumes(spec);
  const RenderResult r = renderSpec(spec, volumes, request);
  writeExr(o.out, r.image, renderAttributes(spec, r));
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
  cmd->add_option("--method", o->method,
                  "one of " + renderMethodNames() + " (default: the spec's renderer.method)");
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
