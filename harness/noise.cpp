#include "noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvr::harness {

cv::Mat noiseFilteredDifference(const cv::Mat& d, const cv::Mat& mask, const std::vector<FilterStep>& cascade) {
  return applyCascade(d, mask, cascade);
}

cv::Mat noiseImage(const cv::Mat& d, const cv::Mat& nf) { return d - nf; }

double M_noise(const cv::Mat& x, const cv::Mat& mask) { return cv::norm(x, cv::NORM_L1, mask); }

std::optional<double> signalToNoise(const cv::Mat& benchmark, const cv::Mat& mask, double mNoise) {
  if (!(mNoise > 0)) return std::nullopt;
  const int n = cv::countNonZero(mask);
  return n ? cv::mean(benchmark, mask)[0] * n / mNoise : 0.0;
}

NoiseDistribution noiseDistribution(const cv::Mat& x, const cv::Mat& mask) {
  NoiseDistribution r;
  const std::vector<float> v = maskedValues(x, mask);
  if (v.empty()) return r;
  const double n = double(v.size());
  double s1 = 0;
  for (float a : v) s1 += a;
  r.mean = s1 / n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (float a : v) {
    const double e = a - r.mean, e2 = e * e;
    m2 += e2;
    m3 += e2 * e;
    m4 += e2 * e2;
  }
  m2 /= n, m3 /= n, m4 /= n;
  r.std = std::sqrt(m2);
  r.histogram = histogram(v, 64);
  if (m2 <= 0) return r;  // constant X: no shape to speak of
  r.skewness = m3 / std::pow(m2, 1.5);
  r.excess_kurtosis = m4 / (m2 * m2) - 3.0;
  const Histogram fine = histogram(v, r.histogram.lo, r.histogram.hi, 4096);  // the same range, found once
  const double halfWidth = std::sqrt(3.0) * r.std;
  double below = 0;  // count of values below the current bin edge
  for (size_t i = 0; i <= fine.counts.size(); ++i) {
    const double edge = fine.lo + double(i) * fine.binWidth();
    const double fn = below / n;
    const double normal = 0.5 * std::erfc(-(edge - r.mean) / (r.std * std::sqrt(2.0)));
    const double uniform = std::clamp((edge - (r.mean - halfWidth)) / (2 * halfWidth), 0.0, 1.0);
    r.ks_normal = std::max(r.ks_normal, std::abs(fn - normal));
    r.ks_uniform = std::max(r.ks_uniform, std::abs(fn - uniform));
    if (i < fine.counts.size()) below += double(fine.counts[i]);
  }
  return r;
}

NoiseTiles noiseTiles(const cv::Mat& x, const cv::Mat& mask, int tiles) {
  NoiseTiles t;
  t.tiles = tiles;
  t.meanAbs = cv::Mat(tiles, tiles, CV_64F, cv::Scalar(std::numeric_limits<double>::quiet_NaN()));
  double s = 0, s2 = 0;
  int used = 0;
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx) {
      const cv::Rect r(tx * x.cols / tiles, ty * x.rows / tiles, (tx + 1) * x.cols / tiles - tx * x.cols / tiles,
                       (ty + 1) * x.rows / tiles - ty * x.rows / tiles);
      if (r.area() == 0) continue;
      const int count = cv::countNonZero(mask(r));
      if (count == 0) continue;
      const double m = cv::norm(x(r), cv::NORM_L1, mask(r)) / count;
      t.meanAbs.at<double>(ty, tx) = m;
      s += m, s2 += m * m, ++used;
    }
  if (used > 0 && s > 0) {
    const double mean = s / used;
    t.variation = std::sqrt(std::max(0.0, s2 / used - mean * mean)) / mean;
  }
  return t;
}

}  // namespace vkvr::harness
