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
  for (double t : thresholds) {
    BlobLevel level;
    level.threshold = t;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(binary(sd, mask, t), labels, stats, centroids, 8, CV_32S);
    std::vector<float> peak(size_t(n), 0.0f);
    for (int y = 0; y < sd.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const float* v = sd.ptr<float>(y);
      for (int x = 0; x < sd.cols; ++x)
        if (l[x] && std::abs(v[x]) > std::abs(peak[size_t(l[x])])) peak[size_t(l[x])] = v[x];
    }
    for (int i = 1; i < n; ++i) {
      const int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (area < minPixels) continue;
      ++level.count;
      level.regions.push_back({area,
                               {stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                                stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT)},
                               {centroids.at<double>(i, 0), centroids.at<double>(i, 1)},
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
