// Ray-marcher frame times: per spec and image size, the first frame of a
// fresh renderer (pipeline creation, the 3-D image's upload) and the median
// of --runs warm frames after it (the 3-D image kept), with the march stage
// alone, the samples (fixed steps) or cell segments (step=cells) taken, their
// rate, and peak RSS. One JSON line per spec and size (bench/raymarch_vs_vtk.py
// reads them). --no-skip-empty: fixed steps fetch every sample, also in
// bricks where the table is zero (the same image; for A/B runs).
//
//   raymarch_bench [--runs N] [--sizes 512,1024] [--approx k=v,...] [--device D] [--no-skip-empty] SPEC...
#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench_stats.h"
#include "spec/spec.h"
#include "vk/raymarch/approximations.h"
#include "vk/raymarch/raymarch_renderer.h"

using namespace vkvr;
using vkvr::bench::median;
using vkvr::bench::peakRssMiB;

namespace {

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::vector<int> sizes = {512, 1024};
  std::string approx, device;
  bool skipEmpty = true;
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--sizes" && i + 1 < argc) sizes = bench::parseSizes(argv[++i]);
    else if (a == "--approx" && i + 1 < argc) approx = argv[++i];
    else if (a == "--device" && i + 1 < argc) device = argv[++i];
    else if (a == "--no-skip-empty") skipEmpty = false;
    else specs.push_back(a);
  }
  if (specs.empty()) {
    std::fprintf(stderr, "usage: raymarch_bench [--runs N] [--sizes 512,1024] [--approx k=v,...] [--device D] [--no-skip-empty] SPEC...\n");
    return 2;
  }
  try {
    const raymarch::Approximations settings = raymarch::parseApproximations(raymarch::splitApproximationList(approx));
    for (const std::string& file : specs) {
      Spec spec = loadSpec(file);
      const std::vector<Volume> volumes = loadVolumes(spec);
      for (int size : sizes) {
        spec.image.width = spec.image.height = size;
        raymarch::RaymarchRenderer renderer(device);  // fresh: the first frame compiles and uploads
        renderer.setSkipEmptySpace(skipEmpty);
        const raymarch::RaymarchResult first = renderer.render(spec, volumes, settings);
        std::vector<double> total, marchMs;
        raymarch::RaymarchResult last;
        for (int r = 0; r < runs; ++r) {
          last = renderer.render(spec, volumes, settings);
          total.push_back(last.stats.totalMs);
          marchMs.push_back(last.stats.marchMs);
        }
        const double frame = median(total), march = median(marchMs);
        const double work = double(settings.step == raymarch::Step::Cells ? last.stats.cells : last.stats.samples);
        nlohmann::json j = {{"spec", file},
                            {"size", size},
                            {"approx", approx},
                            {"skip_empty", skipEmpty},
                            {"device", renderer.deviceName()},
                            {"lattice", last.stats.lattice},
                            {"first_frame_ms", first.stats.totalMs},
                            {"first_upload_ms", first.stats.uploadMs},
                            {"frame_ms", frame},
                            {"fastest_frame_ms", *std::min_element(total.begin(), total.end())},
                            {"march_ms", march},
                            {"frames", total},
                            {"samples", last.stats.samples},
                            {"samples_skipped", last.stats.samplesSkipped},
                            {"cells", last.stats.cells},
                            {"per_s", work / (frame * 1e-3)},
                            {"march_per_s", work / (march * 1e-3)},
                            {"step_length", last.stats.stepLength},
                            {"device_mib", last.stats.deviceBytes / 1048576.0},
                            {"peak_rss_mib", peakRssMiB()}};
        std::printf("%s\n", j.dump().c_str());
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "raymarch_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
