#include "blobs.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vkvr::harness {

namespace {
cv::Mat binary(const cv::Mat& sd, const cv::Mat& mask, double threshold) {
  cv::Mat b = (cv::abs(sd) >= threshold);
  return b & mask;
}
}  // namespace

std::vector<BlobLevel> findBlobs(const cv::Mat& sd, const cv::Mat& mask, const std::vector<double>& thresholds,
                                 int minPixels, int maxListed) {
  std::vector<BlobLevel> levels;
  cv::Mat bin(sd.size(), CV_8U);
  for (double t : thresholds) {
    BlobLevel level;
    level.threshold = t;
    // binary(sd, mask, t) in one pass (cv::compare takes the threshold as a
    // float), and the bounding box of its pixels: the components are found in
    // that box only, which at the higher thresholds is a small part of the image.
    const float ft = float(t);
    int x0 = sd.cols, x1 = -1, y0 = sd.rows, y1 = -1;
    for (int y = 0; y < sd.rows; ++y) {
      const float* v = sd.ptr<float>(y);
      const uchar* m = mask.ptr<uchar>(y);
      uchar* o = bin.ptr<uchar>(y);
      for (int x = 0; x < sd.cols; ++x) o[x] = (m[x] && std::abs(v[x]) >= ft) ? 255 : 0;
      const int first = int(std::find(o, o + sd.cols, uchar(255)) - o);
      if (first == sd.cols) continue;
      int last = sd.cols - 1;
      while (!o[last]) --last;
      x0 = std::min(x0, first), x1 = std::max(x1, last);
      y0 = std::min(y0, y), y1 = y;
    }
    if (x1 < 0) {
      levels.push_back(std::move(level));
      continue;
    }
    // Even corners keep OpenCV's 2 x 2 block grid where it is on the whole
    // image, so the components are numbered in the same order.
    x0 &= ~1, y0 &= ~1;
    const cv::Rect box(x0, y0, x1 - x0 + 1, y1 - y0 + 1);
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(bin(box), labels, stats, centroids, 8, CV_32S);
    std::vector<float> peak(size_t(n), 0.0f);
    for (int y = 0; y < box.height; ++y) {
      const int* l = labels.ptr<int>(y);
      const float* v = sd.ptr<float>(y + y0) + x0;
      for (int x = 0; x < box.width; ++x)
        if (l[x] && std::abs(v[x]) > std::abs(peak[size_t(l[x])])) peak[size_t(l[x])] = v[x];
    }
    for (int i = 1; i < n; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (area < minPixels) continue;
      ++level.count;
      // The centroid as OpenCV computes it on the whole image: the exact sum
      // of the coordinates over the area (the box's sum is recovered exactly).
      auto centroid = [&](int axis, int origin) {
        const double sum = std::round(centroids.at<double>(i, axis) * area);
        return (sum + double(area) * origin) / area;
      };
      level.regions.push_back({area,
                               {stats.at<int>(i, cv::CC_STAT_LEFT) + x0, stats.at<int>(i, cv::CC_STAT_TOP) + y0,
                                stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)},
                               {centroid(0, x0), centroid(1, y0)},
                               peak[size_t(i)]});
    }
    std::stable_sort(level.regions.begin(), level.regions.end(),
                     [](const BlobRegion& a, const BlobRegion& b) { return a.pixels > b.pixels; });
    if (int(level.regions.size()) > maxListed) level.regions.resize(size_t(maxListed));
    levels.push_back(std::move(level));
  }
  return levels;
}

cv::Mat blobLabels(const cv::Mat& sd, const cv::Mat& mask, double threshold, int minPixels) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(binary(sd, mask, threshold), labels, stats, centroids, 8, CV_32S);
  std::vector<int> keep(size_t(n), 0);
  for (int i = 1; i < n; ++i) keep[size_t(i)] = stats.at<int>(i, cv::CC_STAT_AREA) >= minPixels ? i : 0;
  for (int y = 0; y < labels.rows; ++y) {
    int* l = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) l[x] = keep[size_t(l[x])];
  }
  return labels;
}

}  // namespace vkvr::harness
