// vkvr study SPEC --sweep KEY=v1,v2,... [--sweep ...] --out DIR [--frames K]
#include <unistd.h>

#include <cstdio>

#include "cmd/commands.h"
#include "study.h"

namespace vkvr::cmd {

void registerStudyCommand(CLI::App& app) {
  struct Options {
    std::string spec, out, device;
    std::vector<std::string> sweeps;
    int threads = 0;
    int frames = harness::kMinStudyFrames;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "study", "Render one projected-tetrahedra variant per swept approximation value, compare each with the "
               "exact benchmark, and write a table, plots and an HTML index");
  cmd->add_option("spec", o->spec, "Generation spec (JSON)")->required();
  cmd->add_option("--sweep", o->sweeps, "KEY=v1,v2,... (repeatable; each variant changes one setting)")->required();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--device", o->device, "Vulkan device for the PT variants");
  cmd->add_option("--threads", o->threads, "Threads for the exact benchmark (default: all cores)");
  cmd->add_option("--frames", o->frames,
                  "Timed frames per variant after its first, untimed one; frame ms is their median (default and "
                  "least: " + std::to_string(harness::kMinStudyFrames) + ")");
  cmd->callback([o] {
    harness::StudyOptions options;
    for (const std::string& s : o->sweeps) options.sweeps.push_back(harness::parseSweep(s));
    options.device = o->device;
    options.threads = o->threads;
    options.frames = o->frames;
    options.progress = ::isatty(2) == 1;
    if (options.progress)
      options.onFrame = [](const harness::StudyFrame& f) {
        std::fprintf(stderr, "study: %s %s frame %.1f ms\n", f.label.c_str(), f.timed ? "timed" : "first", f.ms);
      };
    const auto rows = harness::runStudy(o->spec, options, o->out);
    std::printf("%-28s %10s %10s %12s %14s %12s  %s\n", "variant", "frame ms", "first ms", "M_noise", "M_bias_overall",
                "M_struc", "dominant / alignment");
    for (const auto& r : rows)
      std::printf("%-28s %10.1f %10.1f %12.4g %14.4g %12.4g  %s / %s\n", r.label.c_str(), r.frameMs, r.firstFrameMs,
                  r.combined["noise"]["M_noise"].get<double>(), r.combined["bias"]["M_bias_overall"].get<double>(),
                  r.combined["structured"]["M_struc"].get<double>(), r.dominant.c_str(),
                  r.alignment.empty() ? "-" : r.alignment.c_str());
    std::printf("frame ms: warm, the median of %d frames after a first, untimed one; first ms: that first frame, "
                "with pipeline creation and shader compilation\nstudy index: %s/index.html\n",
                options.frames, o->out.c_str());
  });
}

}  // namespace vkvr::cmd
