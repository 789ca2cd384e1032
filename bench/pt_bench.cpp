// Projected-tetrahedra frame times: per spec and image size, the median over
// --runs frames of the whole frame and of its stages (sort, classification,
// rasterization, read-back), its CPU time (all threads), tets/s, device memory and peak RSS, and
// the fastest frame and rasterization; with
// --compare, the agreement with the exact CPU integrator (max and mean abs per
// channel over non-background pixels) at the first size.
//
//   pt_bench [--runs N] [--sizes 512,1024] [--approx k=v,...] [--compare] SPEC...
// (default specs: SPX, blunt fin, LOx post, tetrahedralised ironProt)
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "exact/exact_integrator.h"
#include "bench_stats.h"
#include "spec/spec.h"
#include "vk/pt/approximations.h"
#include "vk/pt/pt_renderer.h"

using namespace vkvr;
using vkvr::bench::median;
using vkvr::bench::peakRssMiB;

namespace {

// CPU time of all threads of the process (llvmpipe's rasterizer threads
// included): on a shared machine it varies less with load than the frame time.
double cpuMs() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return (u.ru_utime.tv_sec + u.ru_stime.tv_sec) * 1e3 + (u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-3;
}

}  // namespace

int main(int argc, char** argv) {
  int runs = 3;
  std::vector<int> sizes = {512, 1024};
  std::string approx;
  bool compare = false;
  std::vector<std::string> specs;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
    else if (a == "--sizes" && i + 1 < argc) sizes = bench::parseSizes(argv[++i]);
    else if (a == "--approx" && i + 1 < argc) approx = argv[++i];
    else if (a == "--compare") compare = true;
    else specs.push_back(a);
  }
  if (specs.empty())
    for (const char* s : {"specs/spx.json", "specs/bluntfin.json", "specs/loxpost.json", "bench/ironprot.json"})
      specs.push_back(std::string(VKVR_SOURCE_DIR) + "/" + s);

  try {
    const pt::Approximations settings = pt::parseApproximations(pt::splitApproximationList(approx));
    pt::PtRenderer renderer;
    std::printf("device: %s; settings: %s\n", renderer.deviceName().c_str(), approx.empty() ? "all exact" : approx.c_str());
    std::printf("%-14s %5s %9s %10s %8s %10s %8s %9s %9s %9s %9s %9s\n", "spec", "size", "tets", "frame_ms", "cpu_ms", "tets/s",
                "sort_ms", "classify", "raster", "readback", "dev_MiB", "rss_MiB");
    for (const std::string& file : specs) {
      Spec spec = loadSpec(file);
      const std::vector<Volume> volumes = loadVolumes(spec);
      std::string name = file.substr(file.find_last_of('/') + 1);
      name = name.substr(0, name.find('.'));
      for (size_t si = 0; si < sizes.size(); ++si) {
        spec.image.width = spec.image.height = sizes[si];
        renderer.render(spec, volumes, settings);  // warm-up: pipeline compilation
        std::vector<double> total, cpu, sort, setup, classify, raster, readback;
        pt::PtResult last;
        for (int r = 0; r < runs; ++r) {
          const double cpu0 = cpuMs();
          last = renderer.render(spec, volumes, settings);
          cpu.push_back(cpuMs() - cpu0);
          total.push_back(last.stats.totalMs);
          sort.push_back(last.stats.sortMs);
          setup.push_back(last.stats.setupMs);
          classify.push_back(last.stats.classifyMs);
          raster.push_back(last.stats.rasterMs);
          readback.push_back(last.stats.readbackMs);
        }
        const double frame = median(total);
        std::printf("%-14s %5d %9lld %10.1f %8.1f %10.3g %8.1f %9.1f %9.1f %9.1f %9.1f %9.1f\n", name.c_str(), sizes[si],
                    (long long)last.stats.tets, frame, median(cpu), last.stats.tets / (frame * 1e-3), median(sort), median(classify),
                    median(raster), median(readback), last.stats.deviceBytes / 1048576.0, peakRssMiB());
        if (last.stats.cyclesBroken) std::printf("  (%lld visibility cycles broken)\n", (long long)last.stats.cyclesBroken);
        // The fastest frame and rasterization: on a shared machine the least disturbed.
        std::printf("  fastest frame %.1f ms, raster %.1f ms; setup %.1f ms (per-tet pass, buffers); %lld tets cover no "
                    "sample point; %lld drawn by the simple-tet pipeline; %lld runs of one pipeline in %lld draws\n",
                    *std::min_element(total.begin(), total.end()), *std::min_element(raster.begin(), raster.end()),
                    median(setup), (long long)last.stats.culledTets, (long long)last.stats.simpleTets,
                    (long long)last.stats.pipelineRuns, (long long)last.stats.draws);
        if (compare && si == 0) {
          const ImageRGBA exact = renderExact(spec, volumes, ExactOptions{});
          double maxAbs = 0, sum = 0;
          long long n = 0, worst = 0, over = 0;
          for (size_t p = 0; p < exact.rgba.size(); p += 4) {
            if (!(exact.rgba[p + 3] > 0) && !(last.image.rgba[p + 3] > 0)) continue;
            ++n;
            for (int c = 0; c < 4; ++c) {
              const double e = std::fabs(double(exact.rgba[p + c]) - last.image.rgba[p + c]);
              if (e > maxAbs) maxAbs = e, worst = (long long)p / 4;
              sum += e;
              over += c == 0 && e > 1e-3;
            }
          }
          std::printf("  vs exact at %d^2: max abs %.3g (pixel %lld,%lld), mean abs %.3g over %lld non-background pixels, "
                      "%lld with red off by > 1e-3\n", sizes[si], maxAbs, worst % sizes[si], worst / sizes[si],
                      n ? sum / (4.0 * n) : 0.0, n, over);
        }
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pt_bench: %s\n", e.what());
    return 2;
  }
  return 0;
}
