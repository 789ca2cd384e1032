#include "alignment_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "mesh_overlay.h"

namespace vkvr::harness {
namespace {

// The label image of one blob level with the listed regions numbered 1, 2, ...
// in listing order and everything else 0. Labelled exactly as findBlobs does
// (8-connected |SD| >= threshold within the mask) and matched by area and box.
cv::Mat listedLabels(const cv::Mat& sd, const cv::Mat& mask, const BlobLevel& level) {
  cv::Mat labels = cv::Mat::zeros(sd.size(), CV_32S);
  const cv::Mat bin = (cv::abs(sd) >= level.threshold) & mask;
  // The components in the box of the level's pixels only (most of the image
  // at the higher thresholds lies outside it), its corner even as in
  // findBlobs, so that they are numbered in the whole image's order.
  cv::Rect box = cv::boundingRect(bin);
  if (box.empty()) return labels;
  box = cv::Rect(cv::Point(box.x & ~1, box.y & ~1), box.br());
  cv::Mat boxLabels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bin(box), boxLabels, stats, centroids, 8, CV_32S);
  std::vector<int32_t> listed(size_t(n), 0);
  for (size_t r = 0; r < level.regions.size(); ++r) {
    const BlobRegion& region = level.regions[r];
    for (int i = 1; i < n; ++i) {
      const cv::Rect bbox(stats.at<int>(i, cv::CC_STAT_LEFT) + box.x, stats.at<int>(i, cv::CC_STAT_TOP) + box.y,
                          stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
      if (listed[size_t(i)] == 0 && stats.at<int>(i, cv::CC_STAT_AREA) == region.pixels && bbox == region.bbox) {
        listed[size_t(i)] = int32_t(r + 1);
        break;
      }
    }
  }
  for (int j = 0; j < box.height; ++j) {
    const int32_t* from = boxLabels.ptr<int32_t>(j);
    int32_t* l = labels.ptr<int32_t>(j + box.y) + box.x;
    for (int i = 0; i < box.width; ++i) l[i] = listed[size_t(from[i])];
  }
  return labels;
}

void drawPieces(cv::Mat& mask, const ImageSegments& pieces) { mask |= drawSegments(pieces, mask.cols, mask.rows); }

// Where the fitted depth modulation's phase passes a whole turn: its crests.
cv::Mat depthCrests(const DepthShellEvidence& e, const BoundaryDepth& depth, const cv::Mat& region) {
  cv::Mat crests = cv::Mat::zeros(region.size(), CV_8U);
  const cv::Mat& d = depth.field(e.field);
  const auto turn = [&](int j, int i) {
    return std::floor((2.0 * M_PI * d.at<float>(j, i) / e.stepWorld + e.phase) / (2.0 * M_PI));
  };
  for (int j = 0; j + 1 < region.rows; ++j)
    for (int i = 0; i + 1 < region.cols; ++i)
      if (region.at<uint8_t>(j, i) && std::isfinite(d.at<float>(j, i)) && std::isfinite(d.at<float>(j, i + 1)) &&
          std::isfinite(d.at<float>(j + 1, i)) && (turn(j, i) != turn(j, i + 1) || turn(j, i) != turn(j + 1, i)))
        crests.at<uint8_t>(j, i) = 255;
  return crests;
}

std::string percent(double share) {
  char s[32];
  std::snprintf(s, sizeof s, "%.0f%%", 100.0 * share);
  return s;
}

std::string zText(const ClassEvidence& c) {
  char s[64];
  std::snprintf(s, sizeof s, "z %.1f", c.z);
  return s;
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
  a.geometry = alignmentGeometry(spec, volumes, c.mask);
  const Camera camera(spec.view, spec.image);
  std::vector<cv::Mat> sd;
  std::vector<double> benchmarkRms;
  for (const ChannelAnalysis& ch : c.channels) {
    sd.push_back(ch.SD);
    // The none floor is relative to the benchmark's signal over the volume.
    benchmarkRms.push_back(cv::norm(ch.b, cv::NORM_L2, c.mask) /
                           std::sqrt(std::max(1.0, double(cv::countNonZero(c.mask)))));
  }
  std::vector<Alignment> channels = classifyAlignment(sd, a.geometry, benchmarkRms, options);
  poolColourChannels(channels[3], {&channels[0], &channels[1], &channels[2]}, options);
  // Every level's label image, the levels in parallel (each a connected
  // components pass over the whole image).
  std::vector<std::pair<size_t, const BlobLevel*>> levels;
  for (size_t k = 0; k < c.channels.size(); ++k)
    for (const BlobLevel& level : c.channels[k].blobs) levels.push_back({k, &level});
  std::vector<BlobLabels> labelImages(levels.size());
  cv::parallel_for_(cv::Range(0, int(levels.size())), [&](const cv::Range& range) {
    for (int l = range.start; l < range.end; ++l) {
      const auto [k, level] = levels[size_t(l)];
      labelImages[size_t(l)] = {listedLabels(c.channels[k].SD, c.mask, *level), int(level->regions.size())};
    }
  });
  for (size_t k = 0; k < c.channels.size(); ++k) a.channels[k] = channels[k];
  std::vector<LabelledBlobs> blobImages;
  for (size_t l = 0; l < levels.size(); ++l)
    blobImages.push_back({c.channels[levels[l].first].SD, labelImages[l].labels, labelImages[l].blobCount});
  std::vector<std::vector<Alignment>> blobs = classifyBlobs(blobImages, a.geometry, options);
  for (size_t l = 0; l < levels.size(); ++l) a.blobs[levels[l].first].push_back(std::move(blobs[l]));
  const auto cells = attributeCells(camera, volumes, labelImages);
  size_t next = 0;
  for (size_t k = 0; k < c.channels.size(); ++k)
    for (size_t l = 0; l < c.channels[k].blobs.size(); ++l) a.cells[k].push_back(cells[next++]);
  return a;
}

const ImageSegments& gridEvidencePieces(const ComparisonAlignment& a, size_t k) {
  const Alignment& al = a.channels[k];
  return (al.gridChannel >= 0 ? a.channels[size_t(al.gridChannel)] : al).gridDecidingLines().plus;
}

const ImageSegments& tfEvidencePieces(const ComparisonAlignment& a, size_t k) {
  const Alignment& al = a.channels[k];
  return (al.tfChannel >= 0 ? a.channels[size_t(al.tfChannel)] : al).tfLines.plus;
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

std::array<std::vector<ReportPicture>, 4> alignmentPictures(const ComparisonAlignment& a, const Comparison& c) {
  const AlignmentGeometry& g = a.geometry;
  const cv::Size size = c.size;
  const cv::Mat& edges = g.edgeLines;
  const cv::Mat iso = drawSegments(g.isoContours, size.width, size.height);
  const cv::Mat checker = drawSegments(g.checkerboard, size.width, size.height);
  const cv::Vec3b green(60, 200, 0), magenta(255, 0, 255), cyan(255, 200, 0), orange(0, 140, 255);
  std::array<std::vector<ReportPicture>, 4> out;
  for (size_t k = 0; k < c.channels.size(); ++k) {
    const Alignment& al = a.channels[k];
    const cv::Mat& sd = c.channels[k].SD;
    for (const ClassEvidence& cls : al.classes) {
      cv::Mat strong = cv::Mat::zeros(size, CV_8U), faint;
      cv::Vec3b colour;
      std::string what;
      switch (cls.label) {
        case AlignmentLabel::Grid:
          faint = edges, colour = green, what = "projected tet edges (faint), where SD kinks or steps on them (green)";
          drawPieces(strong, gridEvidencePieces(a, k));
          break;
        case AlignmentLabel::Tf:
          faint = iso, colour = magenta,
          what = "breakpoint iso-contours (faint), where SD kinks or steps on them (magenta)";
          drawPieces(strong, tfEvidencePieces(a, k));
          break;
        case AlignmentLabel::View: {
          // The channel whose evidence decided (a colour's, for the combined channel pooled).
          const Alignment& v = al.viewChannel >= 0 ? a.channels[size_t(al.viewChannel)] : al;
          faint = cv::Mat::zeros(size, CV_8U), colour = cyan;
          if (v.viewByRows) {
            what = "rows and columns that stand out (cyan)";
            for (int r : v.rowsColumns.rows) strong.row(r) = 255;
            for (int col : v.rowsColumns.columns) strong.col(col) = 255;
            strong &= g.region;
          } else {
            char step[64];
            std::snprintf(step, sizeof step, "%.4g", v.depthShells.stepWorld);
            what = "crests of SD's oscillation with the " + v.depthShells.field + " (step " + step + ", cyan)";
            strong = depthCrests(v.depthShells, g.depth, g.region);
          }
          if (al.viewChannel >= 0) what += std::string(", from channel ") + kChannelNames[size_t(al.viewChannel)];
          break;
        }
        default:
          colour = orange;
          if (al.rim.z >= std::max({al.checkerboardLines.kink.z, al.checkerboardLines.step.z,
                                    al.checkerboardLines.kink.sparseZ, al.checkerboardLines.step.sparseZ,
                                    al.checkerboardLines.kink.motionZ, al.checkerboardLines.step.motionZ})) {
            faint = cv::Mat::zeros(size, CV_8U), what = "the silhouette, where |SD| rims the volume (orange)";
            strong = g.silhouette.clone();
          } else {
            faint = checker, what = "checkerboard square edges (faint), where SD kinks or steps on them (orange)";
            drawPieces(strong, al.checkerboardLines.plus);
          }
      }
      out[k].push_back({std::string("alignment_") + toString(cls.label),
                        std::string(toString(cls.label)) + ": " + zText(cls) + ", " + percent(cls.share) +
                            " of |SD|. SD (grey) with " + what,
                        overlayPicture(sd, faint, strong, colour)});
    }
    if (al.classes.empty())
      out[k].push_back({"alignment",
                        std::string("alignment: ") + toString(al.label) +
                            ". SD (grey) with the projected tet edges and breakpoint iso-contours (faint green)",
                        overlayPicture(sd, edges | iso, cv::Mat::zeros(size, CV_8U), green)});
  }
  return out;
}

}  // namespace vkvr::harness
