// Full harness analysis (all stages, default filters, no report) of two
// 2048² RGBA float images: a smooth benchmark and a copy with noise, bias and
// blobs added. Prints the median wall time of --runs runs (default 5) after
// one warm-up run, and the process CPU time per run (user + system, all
// threads): on a machine shared with other jobs, wall time measures the
// load, CPU time / cores is what an idle machine would take.
// --stages also prints each stage's thread CPU time (least of 3 runs), run
// serially on one channel (R) as analyzeChannel runs it, and the whole-image
// stages.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <functional>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "analysis.h"
#include "difference.h"

using namespace vkvr::harness;

namespace {
LoadedImage makeImage(int size, bool perturbed) {
  std::mt19937 rng(5);
  std::normal_distribution<float> g(0.0f, 0.02f);
  LoadedImage img;
  img.file = perturbed ? "A" : "B";
  for (int k = 0; k < 4; ++k) img.planes.push_back(cv::Mat::zeros(size, size, CV_32F));
  img.planes[3].setTo(1.0);
  const double c = 0.5 * size, r = 0.45 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double u = (x - c) / r, v = (y - c) / r, r2 = u * u + v * v;
      if (r2 >= 1) continue;
      for (int k = 0; k < 3; ++k) {
        float value = float(0.2 + 0.5 * std::exp(-3 * r2) + 0.1 * std::sin(4 * u + k));
        if (perturbed) value += 0.01f + g(rng);
        img.planes[size_t(k)].at<float>(y, x) = value;
      }
    }
  if (perturbed)
    for (int i = 0; i < 20; ++i)
      for (int k = 0; k < 3; ++k)
        cv::circle(img.planes[size_t(k)], {size / 4 + (i % 5) * size / 10, size / 3 + (i / 5) * size / 10}, 12,
                   0.9, cv::FILLED);
  return img;
}

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Thread CPU time of each stage, single-threaded (cv::setNumThreads(1)), so the
// figures add up to the serial cost of one channel.
void printStages(const LoadedImage& a, const LoadedImage& b) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const CompareOptions o;
  auto time = [](const char* name, const std::function<void()>& stage) {
    double best = 1e30;  // the least of 3 runs: the others' load only ever adds
    for (int run = 0; run < 3; ++run) {
      const double t0 = threadCpuSeconds();
      stage();
      best = std::min(best, threadCpuSeconds() - t0);
    }
    std::printf("  %-28s %7.1f ms\n", name, 1e3 * best);
  };
  cv::Mat mask, D, NF, X, SD;
  ChannelAnalysis c;
  std::printf("stages (thread CPU time, 1 thread, least of 3 runs):\n");
  time("nonBackgroundMask", [&] { mask = nonBackgroundMask(a.planes, b.planes, backgroundPlanes(a.size(), {}), 0.0); });
  time("combinedChannel x2", [&] { (void)combinedChannel(a.planes), (void)combinedChannel(b.planes); });
  time("colorNorms", [&] { (void)colorNorms(a.planes, b.planes); });
  const cv::Mat &ca = a.planes[0], &cb = b.planes[0];
  std::printf("one channel (R):\n");
  time("difference", [&] { D = difference(ca, cb); });
  time("aggregateMetrics", [&] { c.aggregate = aggregateMetrics(D, mask); });
  time("difference histogram", [&] { c.differenceHistogram = histogram(maskedValues(D, mask), 64); });
  time("noiseFilteredDifference", [&] { NF = noiseFilteredDifference(D, mask, o.cascade); });
  time("noiseImage + M_noise + SNR", [&] {
    X = noiseImage(D, NF);
    c.M_noise = M_noise(X, mask);
    c.snr = signalToNoise(cb, mask, c.M_noise);
  });
  time("noiseDistribution", [&] { c.noiseDistribution = noiseDistribution(X, mask); });
  time("noiseTiles", [&] { c.noiseTiles = noiseTiles(X, mask, o.noiseTiles); });
  time("biasMetrics", [&] { c.bias = biasMetrics(cb, NF, mask); });
  time("NF histogram", [&] { c.nfHistogram = histogram(maskedValues(NF, mask), 64); });
  time("structuredDifference+metrics", [&] {
    SD = structuredDifference(NF, mask, c.bias.M_bias);
    c.structured = structuredMetrics(SD, mask);
  });
  time("findBlobs", [&] { c.blobs = findBlobs(SD, mask, o.thresholds, o.minBlobPixels); });
  time("analyzeChannel (all above)", [&] { (void)analyzeChannel("R", ca, cb, mask, o); });
  cv::setNumThreads(threads);
}
}  // namespace

int main(int argc, char** argv) {
  int runs = 5, size = 2048;
  bool stages = false;
  for (int i = 1; i < argc; ++i) stages |= !std::strcmp(argv[i], "--stages");
  for (int i = 1; i + 1 < argc; ++i) {
    if (!std::strcmp(argv[i], "--runs")) runs = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--size")) size = std::atoi(argv[i + 1]);
  }
  const LoadedImage a = makeImage(size, true), b = makeImage(size, false);
  if (stages) printStages(a, b);
  std::vector<double> seconds, cpu;
  for (int i = 0; i <= runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const Comparison c = compareImages(a, b, CompareOptions{});
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double cs = double(std::clock() - c0) / CLOCKS_PER_SEC;
    if (i > 0) seconds.push_back(s), cpu.push_back(cs);  // run 0 warms caches and the thread pool
    if (i == 0)
      std::printf("%dx%d RGBA float, %zu non-background pixels, filters %s, %d OpenCV threads\n", size, size,
                  c.nonbackgroundPixels, toString(c.options.cascade).c_str(), cv::getNumThreads());
  }
  std::sort(seconds.begin(), seconds.end());
  std::sort(cpu.begin(), cpu.end());
  std::printf("harness full analysis: median %.3f s, min %.3f s, max %.3f s over %d runs\n",
              seconds[seconds.size() / 2], seconds.front(), seconds.back(), runs);
  std::printf("harness full analysis: median CPU time %.3f s per run (all threads)\n", cpu[cpu.size() / 2]);
  return 0;
}
