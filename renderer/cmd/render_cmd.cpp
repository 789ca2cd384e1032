// vkvr render SPEC -o OUT.exr [--method exact|pt] [--threads N]   (exact)
//                 [--width W --height H] [--png PREVIEW.png] [--verbose]
//                 [--approx key=value,...] [--device SELECTOR]   (pt)
// Renders a generation spec. The method comes from --method, else from the
// spec's renderer.method; render/render.h picks the renderer and refuses an
// option the method does not take (spec/render_method.h), never ignoring it;
// the writing (EXR with the resolved spec, optional PNG) is shared.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "cmd/commands.h"
#include "image/image.h"
#include "mesh/tet_mesh.h"
#include "render/render.h"
#include "spec/render_method.h"
#include "spec/spec.h"
#include "util/atomic_file.h"
#include "vk/pt/approximations.h"

namespace vkvr::cmd {
namespace {

struct RenderOptions {
  std::string spec, out, method, png;
  std::string approx, device;  // pt: approximation overrides, Vulkan device
  std::optional<int> threads;  // exact
  std::optional<int> width, height;
  bool verbose = false;
};

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

void run(const RenderOptions& o) {
  const auto loadStart = Clock::now();
  RenderRequest request;
  request.method = o.method;
  request.approximations = pt::splitApproximationList(o.approx);
  request.width = o.width;
  request.height = o.height;
  request.device = o.device;
  request.threads = o.threads;
  request.progress = ::isatty(2) == 1;
  request.verbose = o.verbose;
  const Spec spec = resolveRenderSpec(loadSpec(o.spec), request);  // fails before loading
  checkWritable(o.out);
  if (!o.png.empty()) checkWritable(o.png);

  const double specMs = msSince(loadStart);
  const auto meshStart = Clock::now();
  const std::vector<Volume> volumes = loadVolumes(spec);
  const double meshMs = msSince(meshStart);
  const RenderResult r = renderSpec(spec, volumes, request);
  if (o.verbose) {
    int64_t cells = 0;
    for (const Volume& v : volumes) cells += v.cellCount();
    char line[160];
    std::snprintf(line, sizeof line, "load: spec %.1f ms, mesh %.1f ms (%lld cells)\n", specMs, meshMs,
                  static_cast<long long>(cells));
    std::cout << line << r.details;
  }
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
