// Times the alignment stage of `harness compare --spec` (docs/alignment.md):
// the geometry (projected edges, iso-contours, boundary depth), every
// channel's classification and every listed blob's, as the CLI runs them, on
// two images and the benchmark's spec. Prints the median of --runs runs of
// each part, and the combined channel's classes.
//
//   alignment_bench A.exr B.exr SPEC.json [--runs N]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <ctime>

#include "alignment_stage.h"
#include "bench_stats.h"
#include "analysis.h"
#include "image_loading.h"
#include "util/error.h"

namespace {
// CPU time of the process (all threads): what the stage costs when the
// machine is shared, where wall time measures the queue.
double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vkvr::harness;
  using vkvr::bench::median;
  if (argc < 4) {
    std::fprintf(stderr, "usage: alignment_bench A.exr B.exr SPEC.json [--runs N]\n");
    return 2;
  }
  int runs = 5;
  for (int i = 4; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], "--runs") == 0) runs = std::max(1, std::atoi(argv[i + 1]));
  try {
    vkvr::Spec spec = vkvr::loadSpec(argv[3]);
    CompareOptions options;
    options.background = spec.background;
    const Comparison c = compareImages(loadImage(argv[1]), loadImage(argv[2]), options);
    // The spec's camera at the images' size, as alignComparison takes it.
    spec.image.width = c.size.width;
    spec.image.height = c.size.height;
    const std::vector<vkvr::Volume> volumes = vkvr::loadVolumes(spec);
    size_t tets = 0;
    for (const vkvr::Volume& v : volumes) tets += v.mesh.tets.size();
    std::vector<double> stage, stageCpu, geometry, channels;
    ComparisonAlignment a;
    const auto seconds = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    for (int r = 0; r < runs; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      const double cpu0 = cpuSeconds();
      a = alignComparison(c, spec, volumes);
      stage.push_back(seconds(t0));
      stageCpu.push_back(cpuSeconds() - cpu0);
      // The parts: the geometry, then the four channels' image-level tests.
      t0 = std::chrono::steady_clock::now();
      const AlignmentGeometry g = alignmentGeometry(spec, volumes, c.mask);
      geometry.push_back(seconds(t0));
      std::vector<cv::Mat> sd;
      for (const ChannelAnalysis& ch : c.channels) sd.push_back(ch.SD);
      t0 = std::chrono::steady_clock::now();
      classifyAlignment(sd, g, std::vector<double>(4, 1.0));
      channels.push_back(seconds(t0));
    }
    int blobs = 0;
    for (const auto& channel : a.blobs)
      for (const auto& level : channel) blobs += int(level.size());
    std::printf("%s vs %s: %dx%d, %zu tets, %zu projected edges, %zu iso-contour pieces, %d listed blobs\n", argv[1],
                argv[2], c.size.width, c.size.height, tets, a.geometry.edges.size(), a.geometry.isoContours.size(),
                blobs);
    std::printf("alignment stage: median %.3f s wall over %d runs (min %.3f, max %.3f), %.3f s CPU (all %d threads)\n",
                median(stage), runs, *std::min_element(stage.begin(), stage.end()),
                *std::max_element(stage.begin(), stage.end()), median(stageCpu), cv::getNumThreads());
    std::printf("  of which: geometry %.3f s, image-level tests of the 4 channels %.3f s; the rest (blobs, cells) %.3f s\n",
                median(geometry), median(channels), median(stage) - median(geometry) - median(channels));
    std::printf("combined: %s", toString(a.channels[3].label));
    for (const ClassEvidence& cls : a.channels[3].classes)
      std::printf("  %s (z %.1f, share %.2f)", toString(cls.label), cls.z, cls.share);
    std::printf("\n");
    return 0;
  } catch (const vkvr::InputError& e) {
    std::fprintf(stderr, "alignment_bench: %s\n", e.what());
    return 2;
  }
}
