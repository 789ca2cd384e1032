#include "bias.h"

#include <cmath>
#include <algorithm>
#include <vector>

#include "metrics.h"

namespace vkvr::harness {

namespace {
void medians(const cv::Mat& benchmark, const cv::Mat& nf, const cv::Mat& mask, double& ma, double& mb,
             size_t& n) {
  // The masked values of B + NF (the denoised A) and of B, in one pass.
  std::vector<float> a, b;
  a.reserve(size_t(cv::countNonZero(mask)));
  b.reserve(a.capacity());
  for (int y = 0; y < benchmark.rows; ++y) {
    const float *pb = benchmark.ptr<float>(y), *pn = nf.ptr<float>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < benchmark.cols; ++x)
      if (m[x]) a.push_back(pb[x] + pn[x]), b.push_back(pb[x]);
  }
  n = b.size();
  ma = median(a);
  mb = median(b);
}
}  // namespace

double M_bias(const cv::Mat& benchmark, const cv::Mat& nf, const cv::Mat& mask) {
  double ma, mb;
  size_t n;
  medians(benchmark, nf, mask, ma, mb, n);
  return ma - mb;
}

double M_bias2(const cv::Mat& nf, const cv::Mat& mask, double binWidth) {
  if (cv::countNonZero(mask) == 0) return 0.0;
  double lo, hi;
  cv::minMaxLoc(nf, &lo, &hi, nullptr, nullptr, mask);
  const long first = long(std::floor(lo / binWidth + 0.5)), last = long(std::floor(hi / binWidth + 0.5));
  std::vector<size_t> count(size_t(last - first + 1), 0);
  std::vector<double> sum(count.size(), 0.0);
  for (int y = 0; y < nf.rows; ++y) {
    const float* v = nf.ptr<float>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < nf.cols; ++x)
      if (m[x]) {
        const size_t k = size_t(long(std::floor(v[x] / binWidth + 0.5)) - first);
        ++count[k];
        sum[k] += v[x];
      }
  }
  const size_t best = size_t(std::max_element(count.begin(), count.end()) - count.begin());
  return sum[best] / double(count[best]);
}

BiasMetrics biasMetrics(const cv::Mat& benchmark, const cv::Mat& nf, const cv::Mat& mask) {
  BiasMetrics r;
  medians(benchmark, nf, mask, r.median_a_denoised, r.median_b, r.n);
  r.M_bias = r.median_a_denoised - r.median_b;
  r.M_bias_overall = double(r.n) * r.M_bias;
  r.M_bias2 = M_bias2(nf, mask);
  return r;
}

}  // namespace vkvr::harness
