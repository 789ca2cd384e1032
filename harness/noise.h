// The noise stage (Williams & Uselton 1996, Section 4A): the noise-filtered
// difference NF (an edge-preserving filter cascade applied to D), the noise
// image X = diff(D, NF) = D − NF, M_noise = Σ|X|, the signal-to-noise ratio
// ΣB / M_noise, and the distribution of X (its departure from a normal and
// from a uniform law is the paper's edge-blur indicator).
#pragma once

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "filters.h"
#include "metrics.h"

namespace vkvr::harness {

cv::Mat noiseFilteredDifference(const cv::Mat& d, const cv::Mat& mask,
                                const std::vector<FilterStep>& cascade = defaultCascade());

// X = D − NF (zero on background, where the filters pass D through).
cv::Mat noiseImage(const cv::Mat& d, const cv::Mat& nf);

// Σ|X| over non-background pixels.
double M_noise(const cv::Mat& x, const cv::Mat& mask);

// ΣB over non-background pixels divided by M_noise; empty when M_noise = 0.
std::optional<double> signalToNoise(const cv::Mat& benchmark, const cv::Mat& mask, double mNoise);

struct NoiseDistribution {
  double mean = 0, std = 0, skewness = 0;
  double excess_kurtosis = 0;  // 0 for a normal law, −1.2 for a uniform one
  // Kolmogorov–Smirnov distances sup|F_n − F| to the normal law and to the
  // uniform law with X's mean and standard deviation (computed on a
  // 4096-bin cumulative histogram, so exact to within one bin's mass).
  double ks_normal = 0, ks_uniform = 0;
  Histogram histogram;  // 64 bins over [min, max] of X
};
NoiseDistribution noiseDistribution(const cv::Mat& x, const cv::Mat& mask);

// Where the noise lies: the image cut into tiles×tiles tiles; per tile the
// mean |X| over its non-background pixels (NaN where it has none).
struct NoiseTiles {
  int tiles = 8;
  cv::Mat meanAbs;  // CV_64F, tiles×tiles
  // Coefficient of variation of the tile means (std / mean over tiles with
  // pixels): near 0 when noise is spread evenly, large when it is local.
  double variation = 0;
};
NoiseTiles noiseTiles(const cv::Mat& x, const cv::Mat& mask, int tiles = 8);

}  // namespace vkvr::harness
