// harness compare: the whole Williams & Uselton (1996) Section 4 pipeline on
// two images, A (under test) and B (the benchmark):
//   D = diff(A, B) → aggregate metrics → NF = noise filter cascade(D)
//   → X = D − NF, M_noise → M_bias = Median(B + NF) − Median(B)
//   → SD = NF − M_bias, M_struc, blobs → dominant class.
// Each channel R, G, B and "combined" (the per-pixel mean of R, G, B) is
// analysed on its own; the colour norms look at R, G, B together.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "bias.h"
#include "blobs.h"
#include "filters.h"
#include "image_loading.h"
#include "metrics.h"
#include "noise.h"
#include "spec/spec.h"
#include "spec_diff.h"
#include "structure.h"
#include "verdict.h"

namespace vkvr::harness {

struct CompareOptions {
  std::vector<FilterStep> cascade = defaultCascade();
  std::vector<double> thresholds = kDefaultBlobThresholds;
  int minBlobPixels = kDefaultMinBlobPixels;
  std::optional<BackgroundSpec> background;  // none: black
  double backgroundTolerance = 0.0;
  int noiseTiles = 8;
};

inline constexpr std::array<const char*, 4> kChannelNames = {"R", "G", "B", "combined"};

struct ChannelAnalysis {
  std::string name;
  cv::Mat a, b;           // the channel of A and B
  cv::Mat D, NF, X, SD;   // aggregate, noise-filtered, noise and structured difference images
  AggregateMetrics aggregate;
  Histogram differenceHistogram;  // signed D over non-background pixels
  double M_noise = 0;
  std::optional<double> snr;
  NoiseDistribution noiseDistribution;
  NoiseTiles noiseTiles;
  BiasMetrics bias;
  Histogram nfHistogram;
  StructuredMetrics structured;
  std::vector<BlobLevel> blobs;
  Verdict verdict;
};

struct Comparison {
  std::string fileA, fileB;
  cv::Size size;
  cv::Mat mask;  // CV_8U, 255 = non-background
  size_t nonbackgroundPixels = 0;
  std::array<ChannelAnalysis, 4> channels;  // R, G, B, combined
  AggregateMetrics l2, linf, deltaE;
  SpecDiff specDiff;
  CompareOptions options;
};

// The stages for one channel (a, b: CV_32F planes of A and B).
ChannelAnalysis analyzeChannel(const std::string& name, const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask,
                               const CompareOptions& options);

// Throws InputError when the sizes differ (naming both files and sizes).
Comparison compareImages(const LoadedImage& a, const LoadedImage& b, const CompareOptions& options);

}  // namespace vkvr::harness
