#include "analysis.h"

#include <array>
#include <utility>
#include <vector>

#include "difference.h"
#include "util/error.h"

namespace vkvr::harness {

ChannelAnalysis analyzeChannel(const std::string& name, const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask,
                               const CompareOptions& options) {
  ChannelAnalysis c;
  c.name = name;
  c.a = a;
  c.b = b;
  c.D = difference(a, b);
  std::vector<float> d = maskedValues(c.D, mask);
  c.differenceHistogram = histogram(d, 64);
  c.aggregate = aggregateMetrics(std::move(d));
  c.NF = noiseFilteredDifference(c.D, mask, options.cascade);
  c.X = noiseImage(c.D, c.NF);
  c.M_noise = M_noise(c.X, mask);
  c.snr = signalToNoise(b, mask, c.M_noise);
  c.noiseDistribution = noiseDistribution(c.X, mask);
  c.noiseTiles = noiseTiles(c.X, mask, options.noiseTiles);
  c.bias = biasMetrics(b, c.NF, mask);
  c.nfHistogram = histogram(maskedValues(c.NF, mask), 64);
  c.SD = structuredDifference(c.NF, mask, c.bias.M_bias);
  c.structured = structuredMetrics(c.SD, mask);
  c.blobs = findBlobs(c.SD, mask, options.thresholds, options.minBlobPixels);
  c.verdict = classifyDifference(c.M_noise, c.bias.M_bias_overall, c.structured.M_struc);
  return c;
}

Comparison compareImages(const LoadedImage& a, const LoadedImage& b, const CompareOptions& options) {
  if (a.size() != b.size())
    throw InputError(a.file.string(), "",
                     "size " + std::to_string(a.size().width) + "x" + std::to_string(a.size().height) +
                         " differs from " + b.file.string() + "'s " + std::to_string(b.size().width) + "x" +
                         std::to_string(b.size().height) + " (expected equal sizes)");
  Comparison r;
  r.fileA = a.file.string();
  r.fileB = b.file.string();
  r.size = a.size();
  r.options = options;
  r.mask = nonBackgroundMask(a.planes, b.planes, backgroundPlanes(r.size, options.background),
                             options.backgroundTolerance);
  r.nonbackgroundPixels = size_t(cv::countNonZero(r.mask));
  const ColorNorms norms = colorNorms(a.planes, b.planes);
  // The channels and the colour norms' aggregates are independent: one task
  // each, the long ones first (combined, which also forms its planes, then R,
  // G, B), taken by the cores as they come free. Nested parallel_for_ calls
  // (inside the filters) then run serially in each.
  const std::array<std::pair<const cv::Mat*, AggregateMetrics*>, 3> normTasks = {
      {{&norms.l2, &r.l2}, {&norms.linf, &r.linf}, {&norms.deltaE, &r.deltaE}}};
  cv::parallel_for_(cv::Range(0, 7), [&](const cv::Range& range) {
    for (int task = range.start; task < range.end; ++task)
      if (task == 0) {
        r.channels[3] = analyzeChannel("combined", combinedChannel(a.planes), combinedChannel(b.planes), r.mask,
                                       options);
      } else if (task < 4) {
        const size_t k = size_t(task - 1);
        r.channels[k] = analyzeChannel(kChannelNames[k], a.planes[k], b.planes[k], r.mask, options);
      } else {
        *normTasks[size_t(task - 4)].second = aggregateMetrics(*normTasks[size_t(task - 4)].first, r.mask);
      }
  }, 7);
  r.specDiff = specDiff(a.attributes, b.attributes);
  return r;
}

}  // namespace vkvr::harness
