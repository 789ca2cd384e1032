#include "metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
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

namespace {

// Order-preserving map of a float's bits to an unsigned key (negative values
// bit-flipped), so that order statistics come from counting, not sorting.
uint32_t orderedKey(float v) {
  uint32_t u;
  std::memcpy(&u, &v, sizeof u);
  return (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

float fromOrderedKey(uint32_t k) {
  const uint32_t u = (k & 0x80000000u) ? (k & 0x7fffffffu) : ~k;
  float v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

// The values at the given ranks (0-based, ascending; each < values.size()),
// exactly: one counting pass over the keys' high 16 bits finds each rank's
// bucket, a second over the low 16 bits of those buckets' keys finds the value.
// Two linear passes instead of a selection per rank.
std::vector<float> orderStatistics(const std::vector<float>& values, const std::vector<size_t>& ranks) {
  // 32-bit counts (the values come from one cv::Mat: fewer than 2^31), so
  // that a histogram takes 256 KB of cache, not 512.
  std::vector<uint32_t> high(size_t(1) << 16, 0);
  for (float v : values) ++high[orderedKey(v) >> 16];
  std::vector<uint32_t> bucket(ranks.size());
  std::vector<size_t> within(ranks.size());
  for (size_t r = 0; r < ranks.size(); ++r) {
    size_t below = 0, b = 0;
    while (below + high[b] <= ranks[r]) below += high[b++];
    bucket[r] = uint32_t(b);
    within[r] = ranks[r] - below;
  }
  // slot[b]: which of the (at most ranks.size()) low-bit histograms bucket b uses.
  std::vector<int> slot(size_t(1) << 16, -1);
  int used = 0;
  for (uint32_t b : bucket)
    if (slot[b] < 0) slot[b] = used++;
  std::vector<uint32_t> low(size_t(used) << 16, 0);
  for (float v : values) {
    const uint32_t k = orderedKey(v);
    if (const int s = slot[k >> 16]; s >= 0) ++low[(size_t(s) << 16) + (k & 0xffffu)];
  }
  std::vector<float> out(ranks.size());
  for (size_t r = 0; r < ranks.size(); ++r) {
    const uint32_t* count = &low[size_t(slot[bucket[r]]) << 16];
    size_t below = 0, l = 0;
    while (below + count[l] <= within[r]) below += count[l++];
    out[r] = fromOrderedKey(bucket[r] << 16 | uint32_t(l));
  }
  return out;
}

}  // namespace

double median(const std::vector<float>& values) {
  const size_t n = values.size();
  if (n == 0) return 0;
  if (n % 2) return orderStatistics(values, {n / 2})[0];
  const std::vector<float> mid = orderStatistics(values, {n / 2 - 1, n / 2});
  return 0.5 * (double(mid[0]) + double(mid[1]));
}

AggregateMetrics aggregateMetrics(const cv::Mat& d, const cv::Mat& mask) {
  return aggregateMetrics(maskedValues(d, mask));
}

AggregateMetrics aggregateMetrics(std::vector<float> v) {
  AggregateMetrics m;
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
  // Mid-mean: the values of ranks q to n - q - 1. Those strictly between the
  // two end values count in full; of the end values themselves, only as many
  // copies as fall inside the ranks.
  const size_t q = m.n / 4;
  // The mid-mean's end values and the median's one or two middle values, in one go.
  const std::vector<float> at = orderStatistics(v, {q, m.n - q - 1, (m.n - 1) / 2, m.n / 2});
  const uint32_t lowKey = orderedKey(at[0]), highKey = orderedKey(at[1]);
  double mid = 0;
  size_t below = 0, atLow = 0, above = 0, atHigh = 0;
  for (float x : v) {
    const uint32_t k = orderedKey(x);
    if (k < lowKey) ++below;
    else if (k == lowKey) ++atLow;
    if (k > highKey) ++above;
    else if (k == highKey) ++atHigh;
    if (k > lowKey && k < highKey) mid += x;
  }
  if (lowKey == highKey) mid = double(m.n - 2 * q) * at[0];
  else mid += double(below + atLow - q) * at[0] + double(above + atHigh - q) * at[1];
  m.midmean = mid / double(m.n - 2 * q);
  m.median = m.n % 2 ? double(at[3]) : 0.5 * (double(at[2]) + double(at[3]));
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
  const cv::Size size = a[0].size();
  ColorNorms c{cv::Mat(size, CV_32F), cv::Mat(size, CV_32F), cv::Mat(size, CV_32F)};
  // Bands of rows, in parallel, so that the CIELAB planes of a band stay in
  // cache. cvtColor converts each row on its own, so the values are those of
  // one conversion of the whole image; the float arithmetic is the one the
  // whole-image matrix expressions did, in the same order.
  constexpr int kBand = 16;
  // OpenCV builds its CIELAB tables on the first conversion; built on a pool
  // thread, LeakSanitizer reports them as leaked, so build them here first.
  cv::Mat lab;
  cv::cvtColor(cv::Mat(1, 1, CV_32FC3, cv::Scalar::all(0.5)), lab, cv::COLOR_RGB2Lab);
  cv::parallel_for_(cv::Range(0, (size.height + kBand - 1) / kBand), [&](const cv::Range& bands) {
    cv::Mat rgbA, rgbB, labA, labB;
    for (int band = bands.start; band < bands.end; ++band) {
      const int y0 = band * kBand, rows = std::min(kBand, size.height - y0);
      rgbA.create(rows, size.width, CV_32FC3);
      rgbB.create(rows, size.width, CV_32FC3);
      for (int r = 0; r < rows; ++r) {
        const int y = y0 + r;
        const float *a0 = a[0].ptr<float>(y), *a1 = a[1].ptr<float>(y), *a2 = a[2].ptr<float>(y);
        const float *b0 = b[0].ptr<float>(y), *b1 = b[1].ptr<float>(y), *b2 = b[2].ptr<float>(y);
        float *l2 = c.l2.ptr<float>(y), *linf = c.linf.ptr<float>(y);
        float *pa = rgbA.ptr<float>(r), *pb = rgbB.ptr<float>(r);
        for (int x = 0; x < size.width; ++x) {
          const float d0 = a0[x] - b0[x], d1 = a1[x] - b1[x], d2 = a2[x] - b2[x];
          l2[x] = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
          linf[x] = std::max(std::max(std::abs(d0), std::abs(d1)), std::abs(d2));
          const float va[3] = {a0[x], a1[x], a2[x]}, vb[3] = {b0[x], b1[x], b2[x]};
          for (int k = 0; k < 3; ++k) {
            pa[3 * x + k] = std::max(std::min(va[k], 1.0f), 0.0f);
            pb[3 * x + k] = std::max(std::min(vb[k], 1.0f), 0.0f);
          }
        }
      }
      cv::cvtColor(rgbA, labA, cv::COLOR_RGB2Lab);
      cv::cvtColor(rgbB, labB, cv::COLOR_RGB2Lab);
      for (int r = 0; r < rows; ++r) {
        const float *la = labA.ptr<float>(r), *lb = labB.ptr<float>(r);
        float* dE = c.deltaE.ptr<float>(y0 + r);
        for (int x = 0; x < size.width; ++x) {
          const float dl = la[3 * x] - lb[3 * x], da = la[3 * x + 1] - lb[3 * x + 1],
                      db = la[3 * x + 2] - lb[3 * x + 2];
          dE[x] = std::sqrt(dl * dl + da * da + db * db);
        }
      }
    }
  });
  return c;
}

}  // namespace vkvr::harness
