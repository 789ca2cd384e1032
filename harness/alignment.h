// Alignment of structured difference (Williams & Uselton 1996, Section 4C):
// structured objects "can be classified as to alignment: as grid or cell
// aligned, view aligned, background aligned, or unaligned"; vkvr adds
// tf-aligned (iso-contours at transfer-function breakpoints) and none (no
// structured difference to speak of). docs/alignment.md explains each score.
//
// Scores are ratios that are about 1 when |SD| is spread without regard to the
// feature and clearly above 1 when it concentrates on it:
//   grid, background, tf: (sum of |SD| on the feature mask) / (the same
//         when |SD| is first spread evenly over the non-background pixels of
//         a window around each pixel). Measured locally, so that a blob where
//         the mesh is dense is not mistaken for one on its edges, and exactly
//         1 for |SD| constant over the volume;
//   view: anisotropy of |SD| towards image rows and columns (effective number
//         of lines it occupies at oblique angles over that at 0 and 90 degrees).
// grid and tf are also scored on |Laplacian SD| (where SD bends or steps), and
// each mask's concentration (the share of the possible excess found on it)
// decides where the mesh is too dense at this resolution for the ratio.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "camera/camera.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"

namespace vkvr::harness {

enum class AlignmentLabel { Grid, View, Background, Tf, Unaligned, None };
const char* toString(AlignmentLabel label);

// gridInterior: the grid score on the projected edges off the background
// mask (the silhouette is made of mesh edges too), which tells a difference
// that follows the mesh inside the volume from one on the silhouette alone.
struct AlignmentScores {
  double grid = 0.0, view = 0.0, background = 0.0, tf = 0.0, gridInterior = 0.0;
};

// The grid and tf ratios computed on |SD| itself (a difference lying on the
// feature: lines, bands) and on |Laplacian SD| (a difference that is smooth
// between the feature's lines and bends or steps on them: the pieces of a
// projected-triangle interpolation, a missorted cell's patch). scores.grid and
// scores.tf are the larger of the two.
struct AlignmentRatios {
  double gridValue = 0.0, gridKink = 0.0, tfValue = 0.0, tfKink = 0.0;
};

// The mask's local coverage c averaged with weight |SD|: the share of the
// difference's surroundings that the mask covers. A ratio score cannot exceed
// 1/coverage, so a mask covering most of it (a dense mesh) leaves the score
// uninformative.
struct AlignmentCoverage {
  double grid = 0.0, background = 0.0, tf = 0.0, gridInterior = 0.0;
};

// How much of the excess over an even spread that the mask leaves room for is
// found on it: (on - expected) / (total - expected), 0 for |SD| that ignores
// the mask, 1 for |SD| wholly on it, at any coverage.
using AlignmentConcentration = AlignmentCoverage;

struct Alignment {
  AlignmentLabel label = AlignmentLabel::None;
  AlignmentScores scores;
  AlignmentCoverage coverage;
  AlignmentConcentration concentration;
  AlignmentRatios ratios;  // image level only
  // RMS(SD) / RMS(B) over non-background pixels (image level only).
  double relativeRms = 0.0;
};

struct AlignmentOptions {
  // "Clearly exceeds 1": see docs/alignment.md for the scores of the
  // constructed cases (alignment_test) that this separates.
  double ratioThreshold = 1.5;
  // A thin line within about 7 degrees of a row or column, 8 pixels or longer,
  // scores above 2; round blobs score about 1, ellipses of aspect 3 about 1.3.
  double viewThreshold = 2.0;
  // Coverage above this leaves a ratio at most 2: too little room to tell.
  double maxCoverage = 0.5;
  // Where the ratio has too little room (a mesh dense at this resolution),
  // the concentration still tells: most of the possible excess on the mask.
  // In the real renders of docs/alignment.md differences with no cause on a
  // mask reach 0.59 on it, those with one 0.83 and more.
  double concentrationThreshold = 0.7;
  // Above this the excess is too small to measure (0 / 0): the real renders
  // scatter from -2 to 1 at coverage 0.97 and more, and separate at 0.85.
  double maxConcentrationCoverage = 0.9;
  // No structured difference to speak of: RMS(SD) / RMS(B) over
  // non-background pixels below this (docs/alignment.md: the real renders'
  // all-exact floating-point differences against the smallest real
  // approximation errors).
  double noneRelativeRms = 1e-5;
  int lineRadiusPx = 1;  // "within about a pixel" of an edge
  int windowPx = 31;     // the neighbourhood of the local coverage c
};

// The feature masks of one benchmark (dilated to lineRadiusPx, CV_8U) and
// their local coverages (CV_32F), made once per spec and non-background mask
// and used for every channel and blob.
struct AlignmentMasks {
  cv::Mat grid;          // projected tet edges
  cv::Mat background;    // silhouette of the non-background mask, checkerboard edges
  cv::Mat tf;            // breakpoint iso-contours
  cv::Mat gridInterior;  // grid off background
  cv::Mat gridCoverage, backgroundCoverage, tfCoverage, gridInteriorCoverage;  // local coverage c
  cv::Mat region;  // non-background
  cv::Mat edgeLines, isoLines;  // undilated, for the report's overlay
};

AlignmentMasks alignmentMasks(const Spec& spec, const std::vector<Volume>& volumes,
                              const cv::Mat& nonBackground, const AlignmentOptions& options = {});

// The whole structured-difference image of one channel: structured = SD
// (signed, CV_32F), nonBackground CV_8U (non-zero = counts), benchmarkRms the
// RMS of the benchmark channel B over non-background pixels (the signal the
// none floor is relative to).
Alignment classifyAlignment(const cv::Mat& structured, const cv::Mat& nonBackground, const AlignmentMasks& masks,
                            double benchmarkRms, const AlignmentOptions& options = {});

// One label per blob of a cv::connectedComponentsWithStats label image
// (CV_32S, 0 = no blob): result[k] for blob label k + 1, scored on the blob's
// pixels alone (its view score is the blob's own shape).
std::vector<Alignment> classifyBlobs(const cv::Mat& absStructured, const cv::Mat& labels, int blobCount,
                                     const cv::Mat& nonBackground, const AlignmentMasks& masks,
                                     const AlignmentOptions& options = {});

// {"label": ..., "scores": {"grid", "view", "background", "tf", "grid_interior"},
//  "coverage" and "concentration": {"grid", "background", "tf",
//  "grid_interior"}, "ratios": {"grid_value",
//  "grid_kink", "tf_value", "tf_kink"}, "relative_rms"}: the value of
// structured.alignment.
nlohmann::json toJson(const Alignment& alignment);
}  // namespace vkvr::harness
