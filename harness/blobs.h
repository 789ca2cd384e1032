// Blobs in the structured difference (Williams & Uselton 1996, Section 4C):
// threshold |SD| at several levels (pixels with |SD| ≥ threshold become 1),
// label the 8-connected regions (cv::connectedComponentsWithStats) and
// describe each. Only non-background pixels can belong to a blob.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace vkvr::harness {

struct BlobRegion {
  int pixels = 0;
  cv::Rect bbox;          // x, y, width, height in pixels
  cv::Point2d centroid;   // pixel coordinates (x right, y down)
  float peak = 0;         // the SD value of largest magnitude in the region (signed)
};

struct BlobLevel {
  double threshold = 0;
  int count = 0;                    // regions of at least minPixels pixels
  std::vector<BlobRegion> regions;  // the largest `maxListed` of them, largest first
};

inline const std::vector<double> kDefaultBlobThresholds = {0.01, 0.02, 0.05, 0.1, 0.2};
inline constexpr int kDefaultMinBlobPixels = 5;

std::vector<BlobLevel> findBlobs(const cv::Mat& sd, const cv::Mat& mask, const std::vector<double>& thresholds,
                                 int minPixels = kDefaultMinBlobPixels, int maxListed = 50);

// The labels image of one threshold (CV_32S, 0 = none), for overlays.
cv::Mat blobLabels(const cv::Mat& sd, const cv::Mat& mask, double threshold, int minPixels);

}  // namespace vkvr::harness
