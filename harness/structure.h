// The structured-difference stage (Williams & Uselton 1996, Section 4C): what
// is left of the noise-filtered difference once the bias is removed,
// SD = NF − M_bias over the non-background pixels (0 on background), and its
// size M_struc = Σ|SD|, with its RMS and mean |SD|.
#pragma once

#include <opencv2/core.hpp>

namespace vkvr::harness {

cv::Mat structuredDifference(const cv::Mat& nf, const cv::Mat& mask, double mBias);

double M_struc(const cv::Mat& sd, const cv::Mat& mask);

struct StructuredMetrics {
  double M_struc = 0, rms = 0, mean = 0;  // mean = M_struc / n
};
StructuredMetrics structuredMetrics(const cv::Mat& sd, const cv::Mat& mask);

}  // namespace vkvr::harness
