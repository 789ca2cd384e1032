#include "structure.h"

#include <cmath>

namespace vkvr::harness {

cv::Mat structuredDifference(const cv::Mat& nf, const cv::Mat& mask, double mBias) {
  cv::Mat sd = cv::Mat::zeros(nf.size(), CV_32F);
  cv::subtract(nf, cv::Scalar(mBias), sd, mask);
  return sd;
}

double M_struc(const cv::Mat& sd, const cv::Mat& mask) { return cv::norm(sd, cv::NORM_L1, mask); }

StructuredMetrics structuredMetrics(const cv::Mat& sd, const cv::Mat& mask) {
  StructuredMetrics m;
  const int n = cv::countNonZero(mask);
  m.M_struc = M_struc(sd, mask);
  if (n == 0) return m;
  const double l2 = cv::norm(sd, cv::NORM_L2, mask);
  m.rms = l2 / std::sqrt(double(n));
  m.mean = m.M_struc / n;
  return m;
}

}  // namespace vkvr::harness
