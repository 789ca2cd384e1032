// Aggregate difference metrics (Williams & Uselton 1996, Section 4): order and
// moment statistics of |d| over the non-background pixels, histograms, and
// the colour norms (per-pixel L2, L∞, CIELAB ΔE) for RGB images.
#pragma once

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace vkvr::harness {

// All on |d| over the n non-background pixels.
struct AggregateMetrics {
  size_t n = 0;
  double sum = 0, max = 0, mean = 0;
  double midmean = 0;  // mean of the middle half: the lowest and highest floor(n/4) values dropped
  // Geometric mean of the non-zero |d| only: a single identical pixel would
  // otherwise make it 0. zero_pixels says how many were left out; 0 when all are.
  double geomean = 0;
  size_t zero_pixels = 0;
  double median = 0;  // the middle value; mean of the two middle ones for even n
  double rms = 0;
  double std = 0, variance = 0;  // of |d| about its mean (population, divisor n)
};

// The masked pixel values of a CV_32F image, row-major.
std::vector<float> maskedValues(const cv::Mat& image, const cv::Mat& mask);

// Median of values (the mean of the two middle ones for an even count); 0 for none.
double median(const std::vector<float>& values);

AggregateMetrics aggregateMetrics(const cv::Mat& d, const cv::Mat& mask);
// The same from the masked values of d (maskedValues(d, mask)).
AggregateMetrics aggregateMetrics(std::vector<float> values);

struct Histogram {
  double lo = 0, hi = 0;  // range covered by the bins; values outside are clamped into the end bins
  std::vector<size_t> counts;
  double binWidth() const { return counts.empty() ? 0 : (hi - lo) / double(counts.size()); }
};
Histogram histogram(const std::vector<float>& values, double lo, double hi, int bins);
// Over the masked range [min, max] of the values (a tiny range is widened).
Histogram histogram(const std::vector<float>& values, int bins);

// Per-pixel colour norms of the RGB difference: L2 = sqrt(dR² + dG² + dB²),
// L∞ = max |dc|, and CIE76 ΔE between A and B in CIELAB (OpenCV's conversion:
// values clamped to [0, 1] and read as sRGB, D65 white).
struct ColorNorms {
  cv::Mat l2, linf, deltaE;
};
ColorNorms colorNorms(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b);

}  // namespace vkvr::harness
