// The bias stage (Williams & Uselton 1996, Section 4B).
//
// What is subtracted from what: the paper's "Median(A) − Median(B) after noise
// removal", with A after noise removal taken as B + NF (the benchmark plus the
// noise-filtered difference, i.e. A with the noise image X removed):
//   M_bias = Median(B + NF) − Median(B), both over the non-background pixels.
// Positive M_bias: A is brighter than the benchmark B.
#pragma once

#include <cstddef>

#include <opencv2/core.hpp>

namespace vkvr::harness {

struct BiasMetrics {
  double M_bias = 0;
  double M_bias_overall = 0;  // n · M_bias, comparable with the cumulative M_noise and M_struc
  double M_bias2 = 0;         // Mode(NF)
  double median_a_denoised = 0, median_b = 0;
  size_t n = 0;
};

double M_bias(const cv::Mat& benchmark, const cv::Mat& nf, const cv::Mat& mask);

// The mode of NF's histogram over non-background pixels: bins of width
// binWidth centred on multiples of binWidth; the result is the mean of the
// values in the fullest bin (lowest such bin on ties), which is exact when
// NF is constant.
double M_bias2(const cv::Mat& nf, const cv::Mat& mask, double binWidth = 1.0 / 256.0);

BiasMetrics biasMetrics(const cv::Mat& benchmark, const cv::Mat& nf, const cv::Mat& mask);

}  // namespace vkvr::harness
