// Alignment of structured difference (Williams & Uselton 1996, Section 4C):
// structured objects "can be classified as to alignment: as grid or cell
// aligned, view aligned, background aligned, or unaligned"; vkvr adds
// tf-aligned (on the iso-contours at transfer-function breakpoints) and none
// (no structured difference to speak of). Several classes can be present in
// one image; each is tested on its own, against what the same SD shows where
// the class's geometry is not (docs/alignment.md):
//   grid: SD kinks or steps across the projected tet edges, on them rather
//         than beside them (line_evidence.h);
//   tf: the same across the projected breakpoint iso-contours;
//   view: single or periodic image rows or columns stand out, or SD
//         oscillates with the depth of the volume's boundary (view_evidence.h);
//   background: |SD| is larger in a rim along the silhouette than just inside
//         it, or SD kinks or steps across the checkerboard's square edges.
// Each test gives a z (a standard normal deviate of its p-value, corrected for
// its sub-tests), a confidence 1 - p and the share of |SD| it explains; a
// class is present when z >= 5 (p <= 2.9e-7) and it explains some of |SD|.
// The summary label is the present class with the largest share.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "boundary_depth.h"
#include "camera/camera.h"
#include "line_evidence.h"
#include "mesh/tet_mesh.h"
#include "spec/spec.h"
#include "view_evidence.h"

namespace vkvr::harness {

enum class AlignmentLabel { Grid, View, Background, Tf, Unaligned, None };
const char* toString(AlignmentLabel label);

struct AlignmentOptions {
  // A class is present at z >= this: p <= 2.9e-7 for a calibrated z. The
  // calibration (alignment_test: lines moved over real renders' SD, noise,
  // smooth blobs) puts the tests' z under "not aligned" at mean <= 0.7, spread
  // <= 1.8, so 5 keeps chance out with a margin (docs/alignment.md).
  double zThreshold = 5.0;
  // ... and explains at least this share of |SD|.
  double minShare = 0.005;
  // No structured difference to speak of: RMS(SD) / RMS(B) over
  // non-background pixels below this (docs/alignment.md: the real renders'
  // all-exact floating-point differences against the smallest real
  // approximation errors).
  double noneRelativeRms = 1e-5;
  LineEvidenceOptions lines;
};

// Segments by the 32 x 32 px cells their bounding boxes meet, so that a blob's
// tests read only the lines near it.
struct SegmentIndex {
  static constexpr int kCellPx = 32;
  int cols = 0, rows = 0;
  std::vector<std::vector<uint32_t>> cells;
};

// The benchmark's geometry in image space, made once per comparison and used
// for every channel and blob.
struct AlignmentGeometry {
  ImageSegments edges;         // projected tet edges
  ImageSegments breakpointEdges;  // those of the tets that hold a breakpoint (breakpointCellEdgeSegments)
  ImageSegments varyingEdges;     // those of the most optically varying wide tets (varyingCellEdgeSegments)
  cv::Mat edgeLines;           // the same drawn (drawSegments)
  ImageSegments isoContours;   // projected breakpoint iso-contours
  ImageSegments checkerboard;  // the checkerboard's square edges (none for a solid background)
  cv::Mat squares;             // CV_8U, 255 on the checkerboard's odd squares (empty for a solid background)
  BoundaryDepth depth;         // where the rays enter and leave the volumes
  bool perspective = false;
  cv::Mat region;       // non-background (CV_8U, 255)
  cv::Mat silhouette;   // region pixels with a 4-neighbour outside it
  cv::Mat rimDistance;  // CV_32F, distance to the nearest non-region pixel (1 on the silhouette)
  // Rows and columns along which projected edges run (within half a degree
  // and half a pixel, over a quarter of the line's non-background pixels),
  // and three either side: structure on them is the grid's, which the view
  // test leaves out.
  std::vector<bool> edgeRows, edgeColumns;
  SegmentIndex edgeIndex, isoIndex, checkerboardIndex;
  // Local coverage (CV_32F): the share of the non-background pixels of the
  // 31 x 31 window around each pixel that lie within a pixel of a projected
  // edge (grid) or iso-contour (tf). Reported, not tested: it says how densely
  // the lines cover the picture (the former mask ratios could not exceed
  // about 1 / coverage; the line tests do not depend on it).
  cv::Mat gridCoverage, tfCoverage;
};

// The local coverage of lines (CV_8U, drawn) over a region (CV_8U): per
// pixel, the share of the region's pixels in the 31 x 31 window around it
// that lie within a pixel of the lines (a 3 x 3 dilation). CV_32F.
cv::Mat localCoverage(const cv::Mat& lines, const cv::Mat& region);

AlignmentGeometry alignmentGeometry(const Spec& spec, const std::vector<Volume>& volumes, const cv::Mat& nonBackground);

// One class's verdict.
struct ClassEvidence {
  AlignmentLabel label = AlignmentLabel::None;
  double z = 0.0, confidence = 0.0, share = 0.0;
  bool present = false;
};

// |SD| in a rim along the silhouette (distance 1-2 px) against just inside
// it (4-7 px): per 16 px tile x = rim sum - rim pixels * inner mean, z = sum x
// / sqrt(sum x^2), contrast = rim mean / inner mean - 1.
struct RimEvidence {
  double z = 0.0, contrast = 0.0, excess = 0.0;  // excess: sum x (|SD| units)
};

struct Alignment {
  AlignmentLabel label = AlignmentLabel::None;
  std::vector<ClassEvidence> classes;         // the present ones, largest share first
  ClassEvidence grid, tf, view, background;   // every class
  // grid: the best of all projected edges (gridLines), those of the tets
  // that hold a breakpoint (breakpointCellLines) and those of the most
  // optically varying wide tets (varyingCellLines; both image level only, for
  // time, as the motion test), corrected for the sets.
  LineEvidence gridLines, breakpointCellLines, varyingCellLines, tfLines, checkerboardLines;
  enum class GridLines { Edges, BreakpointCells, VaryingCells };
  GridLines gridLinesDeciding = GridLines::Edges;  // the set that decided grid
  // Where grid, tf and view were pooled over the colour channels
  // (poolColourChannels): the colour channel whose evidence decided, or -1
  // (the channel's own).
  int gridChannel = -1, tfChannel = -1, viewChannel = -1;
  // One edge set's line evidence, and that of the set that decided grid.
  const LineEvidence& gridLinesOf(GridLines set) const {
    return set == GridLines::BreakpointCells ? breakpointCellLines
           : set == GridLines::VaryingCells  ? varyingCellLines
                                             : gridLines;
  }
  const LineEvidence& gridDecidingLines() const { return gridLinesOf(gridLinesDeciding); }
  RowColumnEvidence rowsColumns;
  DepthShellEvidence depthShells;
  bool viewByRows = true;  // which of the two carries the view class (its z and share)
  RimEvidence rim;
  // The local coverages of AlignmentGeometry averaged with weight |SD| over
  // the tested pixels.
  double gridCoverage = 0.0, tfCoverage = 0.0;
  // RMS(SD) / RMS(B) over non-background pixels (image level only).
  double relativeRms = 0.0;
};

// Every channel's SD (CV_32F, non-background pixels counted, 0 elsewhere) at
// once; benchmarkRms[c] is the RMS of channel c of the benchmark over
// non-background pixels (the signal the none floor is relative to).
std::vector<Alignment> classifyAlignment(const std::vector<cv::Mat>& sd, const AlignmentGeometry& geometry,
                                         const std::vector<double>& benchmarkRms, const AlignmentOptions& options = {});

// The combined channel is the per-pixel mean of R, G and B, in which what the
// colour channels show with opposite signs cancels: a per-vertex colour
// (tf=pre) or an averaged segment (integration=average) shifts the hue across
// a cell, so its kinks on the lines are of one sign in R and the other in G
// (SPX at 512^2, tf=pre: tf z 8.0 in R, 7.4 in G, 4.7 in the mean). The
// image's own grid and tf, reported on the combined channel, are therefore the
// best of the combined channel's and the colour channels' (`colours`, R, G, B
// classified with it by classifyAlignment), corrected for the four; the other
// classes stay the combined channel's. Re-decides the classes and the label.
void poolColourChannels(Alignment& combined, const std::vector<const Alignment*>& colours,
                        const AlignmentOptions& options = {});

// One label per blob of a cv::connectedComponentsWithStats label image
// (CV_32S, 0 = no blob): result[k] for blob label k + 1, every test
// restricted to the blob's pixels (lines count where they cross the blob; the
// depths are the blob's own), but rows and columns, which are compared with
// those around them in the blob's box and 24 px beyond. The label is what
// counts: the depth-shell motion null is taken where it can decide the label
// (a phase z at the threshold), so below it the view z is the phase z alone.
std::vector<Alignment> classifyBlobs(const cv::Mat& sd, const cv::Mat& labels, int blobCount,
                                     const AlignmentGeometry& geometry, const AlignmentOptions& options = {});

// The same for several label images at once (every blob of every image a
// task of its own): result[i] for images[i].
struct LabelledBlobs {
  cv::Mat sd, labels;
  int blobCount = 0;
};
std::vector<std::vector<Alignment>> classifyBlobs(const std::vector<LabelledBlobs>& images,
                                                  const AlignmentGeometry& geometry,
                                                  const AlignmentOptions& options = {});

// The value of structured.alignment (docs/alignment.md, "JSON").
nlohmann::json toJson(const Alignment& alignment);

}  // namespace vkvr::harness
