#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vkvr::harness {

std::vector<float> maskedValues(const cv::Mat& image, const cv::Mat& mask) {
  std::vector<float> out;
  out.reserve(size_t(cv::countNonZero(mask)));
  for (int y = 0; y < image.rows; ++y) {
    const float* v = image.ptr<float>(y);
    const uchar* m = mask.ptr<uchar>(y);
    for (int x = 0; x < image.cols; ++x)
      if (m[x]) out.push_back(v[x]);
  }
  return out;
}

double median(std::vector<float>& values) {
  const size_t n = values.size();
  if (n == 0) return 0;
  auto mid = values.begin() + ptrdiff_t(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  const double upper = *mid;
  if (n % 2) return upper;
  const double lower = *std::max_element(values.begin(), mid);
  return 0.5 * (lower + upper);
}

AggregateMetrics aggregateMetrics(const cv::Mat& d, const cv::Mat& mask) {
  AggregateMetrics m;
  std::vector<float> v = maskedValues(d, mask);
  m.n = v.size();
  if (m.n == 0) return m;
  double sumSq = 0, sumLog = 0;
  for (float& x : v) {
    x = std::abs(x);
    m.sum += x;
    sumSq += double(x) * x;
    m.max = std::max(m.max, double(x));
    if (x > 0) sumLog += std::log(double(x));
    else ++m.zero_pixels;
  }
  const double n = double(m.n);
  m.mean = m.sum / n;
  m.rms = std::sqrt(sumSq / n);
  m.variance = std::max(0.0, sumSq / n - m.mean * m.mean);
  m.std = std::sqrt(m.variance);
  m.geomean = m.zero_pixels < m.n ? std::exp(sumLog / double(m.n - m.zero_pixels)) : 0.0;
  // Mid-mean: partition so that the lowest q and highest q values sit at the ends.
  const size_t q = m.n / 4;
  if (q > 0) {
    std::nth_element(v.begin(), v.begin() + ptrdiff_t(q), v.end());
    std::nth_element(v.begin() + ptrdiff_t(q), v.end() - ptrdiff_t(q), v.end());
  }
  double mid = 0;
  for (size_t i = q; i < m.n - q; ++i) mid += v[i];
  m.midmean = mid / double(m.n - 2 * q);
  // The middle half is already isolated; the median lies within it.
  std::vector<float> middle(v.begin() + ptrdiff_t(q), v.end() - ptrdiff_t(q));
  m.median = median(middle);
  return m;
}

Histogram histogram(const std::vector<float>& values, double lo, double hi, int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.counts.assign(size_t(std::max(bins, 1)), 0);
  const double scale = double(h.counts.size()) / (hi - lo);
  const long last = long(h.counts.size()) - 1;
  for (float v : values) h.counts[size_t(std::clamp(long(std::floor((v - lo) * scale)), 0L, last))]++;
  return h;
}

Histogram histogram(const std::vector<float>& values, int bins) {
  double lo = 0, hi = 0;
  if (!values.empty()) {
    const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
    lo = *mn;
    hi = *mx;
  }
  if (hi - lo < 1e-12) lo -= 0.5e-3, hi += 0.5e-3;
  return histogram(values, lo, hi, bins);
}

ColorNorms colorNorms(const std::vector<cv::Mat>& a, const std::vector<cv::Mat>& b) {
  ColorNorms c;
  cv::Mat d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  cv::sqrt(d0.mul(d0) + d1.mul(d1) + d2.mul(d2), c.l2);
  const cv::Mat a0 = cv::abs(d0), a1 = cv::abs(d1), a2 = cv::abs(d2);
  c.linf = cv::max(cv::max(a0, a1), a2);
  auto lab = [](const std::vector<cv::Mat>& p) {
    cv::Mat rgb, out;
    cv::merge(std::vector<cv::Mat>{p[0], p[1], p[2]}, rgb);
    rgb = cv::max(cv::min(rgb, 1.0), 0.0);
    cv::cvtColor(rgb, out, cv::COLOR_RGB2Lab);
    return out;
  };
  cv::Mat la = lab(a), lb = lab(b), dl = la - lb;
  std::vector<cv::Mat> ch;
  cv::split(dl, ch);
  cv::sqrt(ch[0].mul(ch[0]) + ch[1].mul(ch[1]) + ch[2].mul(ch[2]), c.deltaE);
  return c;
}

}  // namespace vkvr::harness
