#include "alignment.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include <opencv2/imgproc.hpp>

#include "mesh_overlay.h"

namespace vkvr::harness {
namespace {

struct Ratio {
  double score = 0.0, coverage = 0.0, concentration = 0.0;
};

// weights spread evenly over the counted pixels of each window (a box mean):
// the |SD| each pixel would see if the difference took no notice of features.
cv::Mat spreadLocally(const cv::Mat& weights, const cv::Mat& counted, int windowPx) {
  cv::Mat sum, count, countedF;
  counted.convertTo(countedF, CV_32F, 1.0 / 255.0);
  const cv::Size window(windowPx, windowPx);
  cv::boxFilter(weights, sum, CV_32F, window, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(countedF, count, CV_32F, window, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::Mat spread = sum / cv::max(count, 1.0f);
  return spread.mul(countedF);
}

// sum |SD| m over the weighted pixels / sum m spread(|SD|) over the counted
// pixels; coverage = the |SD|-weighted mean of the local coverage c.
Ratio maskRatio(const cv::Mat& weights, const cv::Mat& spread, const cv::Mat& mask, const cv::Mat& coverage) {
  double sum = 0.0, on = 0.0, expected = 0.0, covered = 0.0;
  for (int j = 0; j < mask.rows; ++j) {
    const float* w = weights.ptr<float>(j);
    const float* e = spread.ptr<float>(j);
    const float* c = coverage.ptr<float>(j);
    const uint8_t* m = mask.ptr<uint8_t>(j);
    for (int i = 0; i < mask.cols; ++i) {
      sum += w[i];
      covered += double(w[i]) * c[i];
      if (m[i]) on += w[i], expected += e[i];
    }
  }
  Ratio ratio;
  if (sum > 0.0) ratio.coverage = covered / sum;
  if (expected > 0.0) ratio.score = on / expected;
  // The share of the excess the mask leaves room for: 0 spread, 1 all on it.
  if (sum > expected) ratio.concentration = (on - expected) / (sum - expected);
  return ratio;
}

// The share of the non-background pixels of each pixel's window that lie on
// the mask (of all the window's pixels where none is non-background).
cv::Mat localCoverage(const cv::Mat& mask, const cv::Mat& region, int windowPx) {
  cv::Mat regionCount, onCount, maskCount;
  const cv::Size window(windowPx, windowPx);
  cv::boxFilter(region & mask, onCount, CV_32F, window, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(region, regionCount, CV_32F, window, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(mask, maskCount, CV_32F, window, {-1, -1}, true, cv::BORDER_REPLICATE);
  cv::Mat c(mask.size(), CV_32F);
  for (int j = 0; j < c.rows; ++j)
    for (int i = 0; i < c.cols; ++i) {
      const float n = regionCount.at<float>(j, i);
      c.at<float>(j, i) = n > 0.0f ? onCount.at<float>(j, i) / n : maskCount.at<float>(j, i) / 255.0f;
    }
  return c;
}

// Projection profiles at line angles 0 and 90 degrees (rows, columns) and at
// six oblique angles; the effective number of lines a weight occupies at
// angle phi is (sum P)^2 / sum P^2 over the profile P. A row or column line
// occupies one line at its own angle and many at every oblique angle; a round
// blob the same number at all angles; a line at 15 degrees or more from both
// axes fewer at the nearest oblique angle than at either axis.
constexpr std::array<double, 8> kAnglesDeg = {0, 90, 15, 45, 75, 105, 135, 165};
constexpr int kAxisAngles = 2;

struct Profiles {
  int offset = 0;
  std::array<std::vector<double>, kAnglesDeg.size()> bins;
  std::array<double, kAnglesDeg.size()> sn{}, cs{};

  // Bin coordinates -i sin + j cos lie in [-(width + height), height].
  Profiles(int width, int height) : offset(width + height + 1) {
    for (size_t a = 0; a < kAnglesDeg.size(); ++a) {
      bins[a].assign(size_t(width + 2 * height + 3), 0.0);
      sn[a] = std::sin(kAnglesDeg[a] * std::numbers::pi / 180.0);
      cs[a] = std::cos(kAnglesDeg[a] * std::numbers::pi / 180.0);
    }
    sn[0] = 0.0, cs[0] = 1.0, sn[1] = 1.0, cs[1] = 0.0;  // exact rows and columns
  }
  void add(int i, int j, double w) {
    for (size_t a = 0; a < kAnglesDeg.size(); ++a)
      bins[a][size_t(std::floor(-i * sn[a] + j * cs[a] + 0.5) + offset)] += w;
  }
  // min over oblique angles of the effective line count / min over the axes.
  double anisotropy() const {
    std::array<double, kAnglesDeg.size()> effective{};
    for (size_t a = 0; a < kAnglesDeg.size(); ++a) {
      double s = 0.0, s2 = 0.0;
      for (double p : bins[a]) s += p, s2 += p * p;
      if (s2 == 0.0) return 0.0;
      effective[a] = s * s / s2;
    }
    const double axis = std::min(effective[0], effective[1]);
    const double oblique = *std::min_element(effective.begin() + kAxisAngles, effective.end());
    return oblique / axis;
  }
};

AlignmentLabel decide(const Alignment& a, const AlignmentOptions& o) {
  // The feature masks name a specific cause, rows and columns a generic one
  // (checkerboard edges and the edges of a grid seen face-on are rows and
  // columns too). So: among the masks whose ratio clearly exceeds 1 where the
  // coverage leaves it room, or whose concentration is high where the ratio
  // has no room but the excess still has, the one exceeding its threshold by
  // the largest factor; failing that, view; failing that, unaligned.
  struct Candidate {
    AlignmentLabel label;
    double score, coverage, concentration;
  };
  const Candidate candidates[] = {
      {AlignmentLabel::Grid, a.scores.grid, a.coverage.grid, a.concentration.grid},
      {AlignmentLabel::Background, a.scores.background, a.coverage.background, a.concentration.background},
      {AlignmentLabel::Tf, a.scores.tf, a.coverage.tf, a.concentration.tf},
  };
  const auto factorOf = [&o](const Candidate& c) {
    double factor = 0.0;
    if (c.coverage <= o.maxCoverage) factor = c.score / o.ratioThreshold;
    if (c.coverage <= o.maxConcentrationCoverage)
      factor = std::max(factor, c.concentration / o.concentrationThreshold);
    return factor;
  };
  AlignmentLabel best = AlignmentLabel::Unaligned;
  double bestFactor = 1.0;
  for (const Candidate& c : candidates) {
    const double factor = factorOf(c);
    if (factor > bestFactor) best = c.label, bestFactor = factor;
  }
  // The silhouette is made of projected mesh edges: a difference that
  // qualifies on the interior edges as well follows the mesh, of which the
  // silhouette is part, rather than the background.
  const Candidate interior{AlignmentLabel::Grid, a.scores.gridInterior, a.coverage.gridInterior,
                           a.concentration.gridInterior};
  if (best == AlignmentLabel::Background && factorOf(interior) > 1.0) best = AlignmentLabel::Grid;
  if (best == AlignmentLabel::Unaligned && a.scores.view > o.viewThreshold) best = AlignmentLabel::View;
  return best;
}

void checkInputs(const cv::Mat& absSD, const cv::Mat& nonBackground, const AlignmentMasks& masks) {
  CV_Assert(absSD.type() == CV_32F && nonBackground.type() == CV_8U && absSD.size() == nonBackground.size());
  for (const cv::Mat* m : {&masks.grid, &masks.background, &masks.tf, &masks.gridInterior})
    CV_Assert(m->type() == CV_8U && m->size() == absSD.size());
  for (const cv::Mat* m : {&masks.gridCoverage, &masks.backgroundCoverage, &masks.tfCoverage, &masks.gridInteriorCoverage})
    CV_Assert(m->type() == CV_32F && m->size() == absSD.size());
}

}  // namespace

const char* toString(AlignmentLabel label) {
  switch (label) {
    case AlignmentLabel::Grid: return "grid";
    case AlignmentLabel::View: return "view";
    case AlignmentLabel::Background: return "background";
    case AlignmentLabel::Tf: return "tf";
    case AlignmentLabel::Unaligned: return "unaligned";
    case AlignmentLabel::None: return "none";
  }
  return "none";
}

AlignmentMasks alignmentMasks(const Spec& spec, const std::vector<Volume>& volumes,
                              const cv::Mat& nonBackground, const AlignmentOptions& options) {
  CV_Assert(nonBackground.type() == CV_8U && nonBackground.cols == spec.image.width &&
            nonBackground.rows == spec.image.height);
  const Camera camera(spec.view, spec.image);
  AlignmentMasks masks;
  masks.edgeLines = projectedEdgeLines(camera, volumes);
  masks.isoLines = isoContourLines(camera, volumes, transferBreakpoints(spec.transfer_function));
  masks.grid = dilateLines(masks.edgeLines, options.lineRadiusPx);
  masks.tf = dilateLines(masks.isoLines, options.lineRadiusPx);
  masks.background = dilateLines(
      silhouetteLines(nonBackground) | checkerboardEdgeLines(spec.background, spec.image.width, spec.image.height),
      options.lineRadiusPx);
  masks.gridInterior = masks.grid & ~masks.background;
  const cv::Mat region = nonBackground != 0;
  masks.region = region;
  masks.gridCoverage = localCoverage(masks.grid, region, options.windowPx);
  masks.gridInteriorCoverage = localCoverage(masks.gridInterior, region, options.windowPx);
  masks.backgroundCoverage = localCoverage(masks.background, region, options.windowPx);
  masks.tfCoverage = localCoverage(masks.tf, region, options.windowPx);
  return masks;
}

Alignment classifyAlignment(const cv::Mat& sd, const cv::Mat& nonBackground, const AlignmentMasks& masks,
                            double benchmarkRms, const AlignmentOptions& options) {
  const cv::Mat absSD = cv::abs(sd);
  checkInputs(absSD, nonBackground, masks);
  Alignment a;
  a.label = AlignmentLabel::None;
  const cv::Mat region = nonBackground != 0;
  const int64_t n = cv::countNonZero(region);
  if (n == 0) return a;

  Profiles weighted(absSD.cols, absSD.rows), support(absSD.cols, absSD.rows);
  double sumSquares = 0.0;
  for (int j = 0; j < absSD.rows; ++j) {
    const float* w = absSD.ptr<float>(j);
    const uint8_t* r = region.ptr<uint8_t>(j);
    for (int i = 0; i < absSD.cols; ++i)
      if (r[i]) {
        sumSquares += double(w[i]) * w[i];
        support.add(i, j, 1.0);
        if (w[i] != 0.0f) weighted.add(i, j, w[i]);
      }
  }
  cv::Mat weights = cv::Mat::zeros(absSD.size(), CV_32F);
  absSD.copyTo(weights, region);
  const cv::Mat spread = spreadLocally(weights, region, options.windowPx);
  const Ratio grid = maskRatio(weights, spread, masks.grid, masks.gridCoverage);
  const Ratio background = maskRatio(weights, spread, masks.background, masks.backgroundCoverage);
  const Ratio tf = maskRatio(weights, spread, masks.tf, masks.tfCoverage);
  // Where SD is not locally linear, on pixels whose 3 x 3 neighbourhood is all
  // volume (SD's step to the background at the silhouette is not a kink).
  cv::Mat laplacian, inside;
  cv::Laplacian(sd, laplacian, CV_32F, 1, 1.0, 0.0, cv::BORDER_REPLICATE);
  cv::erode(region, inside, cv::Mat::ones(3, 3, CV_8U), {-1, -1}, 1, cv::BORDER_CONSTANT, 0);
  cv::Mat kinks = cv::Mat::zeros(absSD.size(), CV_32F);
  cv::Mat(cv::abs(laplacian)).copyTo(kinks, inside);
  const cv::Mat kinkSpread = spreadLocally(kinks, region, options.windowPx);
  const Ratio gridKink = maskRatio(kinks, kinkSpread, masks.grid, masks.gridCoverage);
  const Ratio tfKink = maskRatio(kinks, kinkSpread, masks.tf, masks.tfCoverage);
  const Ratio interior = maskRatio(weights, spread, masks.gridInterior, masks.gridInteriorCoverage);
  const Ratio interiorKink = maskRatio(kinks, kinkSpread, masks.gridInterior, masks.gridInteriorCoverage);
  a.ratios = {grid.score, gridKink.score, tf.score, tfKink.score};
  // The larger ratio speaks for the feature, with its own weight's coverage.
  const Ratio& gridBest = gridKink.score > grid.score ? gridKink : grid;
  const Ratio& tfBest = tfKink.score > tf.score ? tfKink : tf;
  const Ratio& interiorBest = interiorKink.score > interior.score ? interiorKink : interior;
  a.scores = {gridBest.score, 0.0, background.score, tfBest.score, interiorBest.score};
  // Normalised by the non-background region's own anisotropy, so that |SD|
  // spread evenly over a wide or tall volume scores 1.
  const double supportAnisotropy = support.anisotropy();
  if (supportAnisotropy > 0.0) a.scores.view = weighted.anisotropy() / supportAnisotropy;
  a.coverage = {gridBest.coverage, background.coverage, tfBest.coverage, interiorBest.coverage};
  a.concentration = {gridBest.concentration, background.concentration, tfBest.concentration,
                     interiorBest.concentration};
  const double rms = std::sqrt(sumSquares / double(n));
  a.relativeRms = benchmarkRms > 0.0 ? rms / benchmarkRms : (rms > 0.0 ? HUGE_VAL : 0.0);
  if (!(a.relativeRms >= options.noneRelativeRms)) return a;
  a.label = decide(a, options);
  return a;
}

std::vector<Alignment> classifyBlobs(const cv::Mat& absSD, const cv::Mat& labels, int blobCount,
                                     const cv::Mat& nonBackground, const AlignmentMasks& masks,
                                     const AlignmentOptions& options) {
  checkInputs(absSD, nonBackground, masks);
  CV_Assert(labels.type() == CV_32S && labels.size() == absSD.size() && blobCount >= 0);
  // Bounding boxes first, so each blob's work stays inside its neighbourhood.
  std::vector<cv::Rect> boxes(static_cast<size_t>(blobCount));
  std::vector<bool> seen(size_t(blobCount), false);
  for (int j = 0; j < labels.rows; ++j) {
    const int32_t* l = labels.ptr<int32_t>(j);
    for (int i = 0; i < labels.cols; ++i) {
      const int32_t k = l[i] - 1;
      if (k < 0 || k >= blobCount) continue;
      const cv::Rect pixel(i, j, 1, 1);
      boxes[k] = seen[k] ? (boxes[k] | pixel) : pixel;
      seen[k] = true;
    }
  }
  const cv::Rect all(0, 0, absSD.cols, absSD.rows);
  std::vector<Alignment> result(static_cast<size_t>(blobCount));
  for (int k = 0; k < blobCount; ++k) {
    if (!seen[k]) continue;  // an empty label (a dropped speck): label none
    const cv::Rect& box = boxes[k];
    // Far enough around the blob to hold all of its spread.
    const int m = options.windowPx / 2 + 1;
    const cv::Rect near = cv::Rect(box.x - m, box.y - m, box.width + 2 * m, box.height + 2 * m) & all;
    const cv::Mat blob = labels(near) == (k + 1);
    cv::Mat weights = cv::Mat::zeros(near.size(), CV_32F);
    absSD(near).copyTo(weights, blob);
    // The blob's own pixels count even where they are background.
    const cv::Mat spread = spreadLocally(weights, masks.region(near) | blob, options.windowPx);
    const Ratio grid = maskRatio(weights, spread, masks.grid(near), masks.gridCoverage(near));
    const Ratio background = maskRatio(weights, spread, masks.background(near), masks.backgroundCoverage(near));
    const Ratio tf = maskRatio(weights, spread, masks.tf(near), masks.tfCoverage(near));
    const Ratio interior = maskRatio(weights, spread, masks.gridInterior(near), masks.gridInteriorCoverage(near));
    // A blob's view score is its own shape: the blob is the support.
    Profiles profile(absSD.cols, absSD.rows);
    for (int j = box.y; j < box.y + box.height; ++j) {
      const float* w = absSD.ptr<float>(j);
      const int32_t* l = labels.ptr<int32_t>(j);
      for (int i = box.x; i < box.x + box.width; ++i)
        if (l[i] == k + 1) profile.add(i, j, std::max(double(w[i]), 1e-30));
    }
    Alignment& a = result[size_t(k)];
    a.scores = {grid.score, profile.anisotropy(), background.score, tf.score, interior.score};
    a.coverage = {grid.coverage, background.coverage, tf.coverage, interior.coverage};
    a.concentration = {grid.concentration, background.concentration, tf.concentration, interior.concentration};
    a.label = decide(a, options);
  }
  return result;
}

nlohmann::json toJson(const Alignment& a) {
  return {{"label", toString(a.label)},
          {"scores", {{"grid", a.scores.grid}, {"view", a.scores.view}, {"background", a.scores.background},
                      {"tf", a.scores.tf}, {"grid_interior", a.scores.gridInterior}}},
          {"coverage", {{"grid", a.coverage.grid}, {"background", a.coverage.background}, {"tf", a.coverage.tf},
                        {"grid_interior", a.coverage.gridInterior}}},
          {"concentration",
           {{"grid", a.concentration.grid}, {"background", a.concentration.background}, {"tf", a.concentration.tf},
            {"grid_interior", a.concentration.gridInterior}}},
          {"ratios", {{"grid_value", a.ratios.gridValue}, {"grid_kink", a.ratios.gridKink},
                      {"tf_value", a.ratios.tfValue}, {"tf_kink", a.ratios.tfKink}}},
          {"relative_rms", a.relativeRms}};
}

}  // namespace vkvr::harness
