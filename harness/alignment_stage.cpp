#include "alignment_stage.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "mesh_overlay.h"

namespace vkvr::harness {
namespace {

// The label image of one blob level with the listed regions numbered 1, 2, ...
// in listing order and everything else 0. Labelled exactly as findBlobs does
// (8-connected |SD| >= threshold within the mask) and matched by area and box.
cv::Mat listedLabels(const cv::Mat& sd, const cv::Mat& mask, const BlobLevel& level) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats((cv::abs(sd) >= level.threshold) & mask, labels, stats, centroids,
                                                 8, CV_32S);
  std::vector<int32_t> listed(size_t(n), 0);
  for (size_t r = 0; r < level.regions.size(); ++r) {
    const BlobRegion& region = level.regions[r];
    for (int i = 1; i < n; ++i) {
      const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                         stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
      if (listed[size_t(i)] == 0 && stats.at<int>(i, cv::CC_STAT_AREA) == region.pixels && box == region.bbox) {
        listed[size_t(i)] = int32_t(r + 1);
        break;
      }
    }
  }
  for (int j = 0; j < labels.rows; ++j) {
    int32_t* l = labels.ptr<int32_t>(j);
    for (int i = 0; i < labels.cols; ++i) l[i] = listed[size_t(l[i])];
  }
  return labels;
}

}  // namespace

ComparisonAlignment alignComparison(const Comparison& c, const Spec& benchmarkSpec, const std::vector<Volume>& volumes,
                                    const AlignmentOptions& options) {
  // The spec's camera at the images' resolution, as `vkvr render --width
  // --height` renders it: the view window is kept, the pixel grid follows.
  Spec spec = benchmarkSpec;
  spec.image.width = c.size.width;
  spec.image.height = c.size.height;
  ComparisonAlignment a;
  a.masks = alignmentMasks(spec, volumes, c.mask, options);
  const Camera camera(spec.view, spec.image);
  for (size_t k = 0; k < c.channels.size(); ++k) {
    const ChannelAnalysis& ch = c.channels[k];
    const cv::Mat absSD = cv::abs(ch.SD);
    // The none floor is relative to the benchmark's signal over the volume.
    const double benchmarkRms =
        cv::norm(ch.b, cv::NORM_L2, c.mask) / std::sqrt(std::max(1.0, double(cv::countNonZero(c.mask))));
    a.channels[k] = classifyAlignment(ch.SD, c.mask, a.masks, benchmarkRms, options);
    for (const BlobLevel& level : ch.blobs) {
      const cv::Mat labels = listedLabels(ch.SD, c.mask, level);
      const int listed = int(level.regions.size());
      a.blobs[k].push_back(classifyBlobs(absSD, labels, listed, c.mask, a.masks, options));
      a.cells[k].push_back(attributeCells(camera, volumes, labels, listed));
    }
  }
  return a;
}

void addAlignmentJson(nlohmann::json& json, const ComparisonAlignment& a, const std::vector<Volume>& volumes) {
  for (size_t k = 0; k < kChannelNames.size(); ++k) {
    nlohmann::json& structured = json.at("channels").at(kChannelNames[k]).at("structured");
    structured["alignment"] = toJson(a.channels[k]);
    nlohmann::json& levels = structured.at("blobs");
    for (size_t l = 0; l < a.blobs[k].size() && l < levels.size(); ++l) {
      nlohmann::json& regions = levels[l].at("regions");
      for (size_t r = 0; r < a.blobs[k][l].size() && r < regions.size(); ++r) {
        regions[r]["alignment"] = toString(a.blobs[k][l][r].label);
        regions[r]["cells"] = cellsJson(a.cells[k][l][r], volumes);
      }
    }
  }
}

std::vector<BlobCells> combinedBlobCells(const ComparisonAlignment& a, const Comparison& c) {
  constexpr size_t kCombined = 3;
  std::vector<BlobCells> out;
  const auto& levels = c.channels[kCombined].blobs;
  for (size_t l = 0; l < a.cells[kCombined].size(); ++l)
    for (size_t r = 0; r < a.cells[kCombined][l].size(); ++r)
      out.push_back({int(r + 1), levels[l].threshold, a.cells[kCombined][l][r]});
  return out;
}

std::array<cv::Mat, 4> alignmentOverlays(const ComparisonAlignment& a, const Comparison& c) {
  std::array<cv::Mat, 4> out;
  for (size_t k = 0; k < c.channels.size(); ++k)
    out[k] = overlayPicture(cv::abs(c.channels[k].SD), a.masks.edgeLines, a.masks.isoLines);
  return out;
}

}  // namespace vkvr::harness
