#include "alignment.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mesh_overlay.h"
#include "visibility_peak.h"

namespace vkvr::harness {
namespace {

constexpr int kRimTilePx = 16;
// The varying cells' edges (varyingCellEdgeSegments): the most varying tets'
// edges up to this many sample points, whatever the image size (a few hundred
// lines: on the blunt fin's average at 512^2 the sparse kink test reaches
// z 8.4 on 10k, 8.7 on 15k, 8.5 on 20k and 6.4 on 40k in R, the many less
// varying cells diluting it), of tets at least this wide in projection.
constexpr int64_t kVaryingCellSamples = 16000;
constexpr double kVaryingCellWidthPx = 3.0;

// The lines of one axis (axis 1: rows, 0: columns) along which segments
// within half a degree of it run, over a quarter of the region's pixels on
// the line, and the three lines either side of them (over which the kink and
// step across a line spread).
std::vector<bool> axisLines(const ImageSegments& segments, int axis, const cv::Mat& region) {
  const int count = axis == 1 ? region.rows : region.cols;
  std::vector<double> covered(size_t(count), 0.0);
  const double tolerance = std::tan(0.5 * M_PI / 180.0);
  for (const ImageSegment& s : segments) {
    const glm::dvec2 d = s.b - s.a;
    const double along = std::abs(d[1 - axis]), across = std::abs(d[axis]);
    if (!(along > 0.0) || across > tolerance * along) continue;
    const int line = int(std::lround(0.5 * (s.a[axis] + s.b[axis])));
    if (line >= 0 && line < count) covered[size_t(line)] += along;
  }
  std::vector<bool> out(static_cast<size_t>(count));
  for (int l = 0; l < count; ++l) {
    const int inRegion = cv::countNonZero(axis == 1 ? region.row(l) : region.col(l));
    if (inRegion == 0 || covered[size_t(l)] < 0.25 * inRegion) continue;
    for (int k = std::max(0, l - 3); k <= std::min(count - 1, l + 3); ++k) out[size_t(k)] = true;
  }
  return out;
}

// |SD| summed over a mask (CV_8U).
double sumOver(const cv::Mat& absSD, const cv::Mat& mask) {
  const int n = cv::countNonZero(mask);
  return n ? cv::mean(absSD, mask)[0] * n : 0.0;
}

}  // namespace

cv::Mat localCoverage(const cv::Mat& lines, const cv::Mat& region) {
  constexpr int kWindowPx = 31;
  cv::Mat near, onRegion, regionF, covered, around;
  cv::dilate(lines, near, cv::Mat::ones(3, 3, CV_8U));
  near &= region;
  near.convertTo(onRegion, CV_32F, 1.0 / 255.0);
  region.convertTo(regionF, CV_32F, 1.0 / 255.0);
  cv::boxFilter(onRegion, covered, CV_32F, {kWindowPx, kWindowPx}, {-1, -1}, false, cv::BORDER_CONSTANT);
  cv::boxFilter(regionF, around, CV_32F, {kWindowPx, kWindowPx}, {-1, -1}, false, cv::BORDER_CONSTANT);
  return covered / cv::max(around, 1.0f);
}

namespace {

// A coverage map's mean with weight |SD| over `counted`.
double weightedCoverage(const cv::Mat& coverage, const cv::Mat& absSD, const cv::Mat& counted) {
  cv::Mat weights = cv::Mat::zeros(absSD.size(), CV_32F);
  absSD.copyTo(weights, counted);
  const double total = cv::sum(weights)[0];
  return total > 0.0 ? cv::sum(weights.mul(coverage))[0] / total : 0.0;
}

// The share of |SD| the lines explain.
double lineShare(const LineEvidence& e, double total) {
  return total > 0.0 ? std::clamp(e.explained / total, 0.0, 1.0) : 0.0;
}

// The strongest of a line family's tests: kink and step, diffuse, sparse and
// against motions.
double strongest(const LineEvidence& e) {
  return std::max({e.kink.z, e.step.z, e.kink.sparseZ, e.step.sparseZ, e.kink.motionZ, e.step.motionZ});
}

// The line tests' verdict: the strongest, corrected for the six (for `sets`
// line sets, six each).
ClassEvidence lineClass(AlignmentLabel label, const LineEvidence& e, double share, int sets = 1) {
  ClassEvidence c;
  c.label = label;
  const double p = std::min(1.0, 6.0 * sets * pOfZ(strongest(e)));
  c.z = zOfP(p);
  c.confidence = 1.0 - p;
  c.share = share;
  return c;
}

// grid: the best of the edge sets' six tests, corrected for all of them (the
// breakpoint cells' and the varying cells' edges are subsets of all edges, so
// the correction is conservative); the share that of the set that decided.
void gridClass(Alignment& a, double total) {
  using Set = Alignment::GridLines;
  a.gridLinesDeciding = Set::Edges;
  int sets = 1;
  for (const Set s : {Set::BreakpointCells, Set::VaryingCells}) {
    const LineEvidence& e = a.gridLinesOf(s);
    if (e.lines == 0) continue;
    ++sets;
    if (strongest(e) > strongest(a.gridDecidingLines())) a.gridLinesDeciding = s;
  }
  const LineEvidence& best = a.gridDecidingLines();
  a.grid = lineClass(AlignmentLabel::Grid, best, lineShare(best, total), sets);
}

RimEvidence rimEvidence(const cv::Mat& absSD, const cv::Mat& counted, const cv::Mat& rimDistance) {
  const int tilesX = (absSD.cols + kRimTilePx - 1) / kRimTilePx, tilesY = (absSD.rows + kRimTilePx - 1) / kRimTilePx;
  std::vector<double> rimSum(size_t(tilesX * tilesY), 0.0), innerSum(rimSum.size(), 0.0);
  std::vector<int> rimCount(rimSum.size(), 0), innerCount(rimSum.size(), 0);
  for (int j = 0; j < absSD.rows; ++j)
    for (int i = 0; i < absSD.cols; ++i) {
      if (!counted.at<uint8_t>(j, i)) continue;
      const float d = rimDistance.at<float>(j, i);
      const size_t t = size_t((j / kRimTilePx) * tilesX + i / kRimTilePx);
      if (d <= 2.0f) rimSum[t] += absSD.at<float>(j, i), ++rimCount[t];
      else if (d >= 4.0f && d <= 7.0f) innerSum[t] += absSD.at<float>(j, i), ++innerCount[t];
    }
  RimEvidence r;
  double squares = 0.0, rimAll = 0.0, innerAll = 0.0;
  int rimN = 0, innerN = 0;
  for (size_t t = 0; t < rimSum.size(); ++t) {
    if (rimCount[t] == 0 || innerCount[t] == 0) continue;
    const double x = rimSum[t] - rimCount[t] * innerSum[t] / innerCount[t];
    r.excess += x, squares += x * x;
    rimAll += rimSum[t], rimN += rimCount[t], innerAll += innerSum[t], innerN += innerCount[t];
  }
  if (squares > 0.0) r.z = r.excess / std::sqrt(squares);
  if (innerAll > 0.0) r.contrast = (rimAll / rimN) / (innerAll / innerN) - 1.0;
  return r;
}

// |SD| on the rows and columns that stand out (one pixel either side), beyond
// what their pixels would hold at the mean |SD| off them.
double rowColumnShare(const RowColumnEvidence& e, const cv::Mat& absSD, const cv::Mat& counted, double total) {
  if (!(total > 0.0) || (e.rows.empty() && e.columns.empty())) return 0.0;
  cv::Mat band = cv::Mat::zeros(absSD.size(), CV_8U);
  for (int r : e.rows) band(cv::Range(std::max(0, r - 1), std::min(absSD.rows, r + 2)), cv::Range::all()) = 255;
  for (int c : e.columns) band(cv::Range::all(), cv::Range(std::max(0, c - 1), std::min(absSD.cols, c + 2))) = 255;
  band &= counted;
  // What the band's pixels would hold at the mean |SD| of the pixels off it.
  const cv::Mat off = counted & ~band;
  const double offPixels = cv::countNonZero(off), inBand = cv::countNonZero(band);
  const double expected = offPixels > 0 ? inBand * sumOver(absSD, off) / offPixels : 0.0;
  return std::clamp((sumOver(absSD, band) - expected) / total, 0.0, 1.0);
}

// The fitted depth modulation's |SD| over all |SD|.
double depthShare(const DepthShellEvidence& e, const cv::Mat& absSD, const cv::Mat& counted,
                  const BoundaryDepth& depth, double total) {
  if (!(total > 0.0) || e.field.empty() || !(e.stepWorld > 0.0)) return 0.0;
  const cv::Mat& d = depth.field(e.field);
  double explained = 0.0;
  for (int j = 0; j < absSD.rows; ++j)
    for (int i = 0; i < absSD.cols; ++i)
      if (counted.at<uint8_t>(j, i) && std::isfinite(d.at<float>(j, i)))
        explained += std::abs(e.amplitude * std::cos(2.0 * M_PI * d.at<float>(j, i) / e.stepWorld + e.phase));
  return std::clamp(explained / total, 0.0, 1.0);
}

// Present classes, largest share first; the label is the first.
void decide(Alignment& a, const AlignmentOptions& options) {
  a.classes.clear();
  for (ClassEvidence* c : {&a.grid, &a.tf, &a.view, &a.background}) {
    c->present = c->z >= options.zThreshold && c->share >= options.minShare;
    if (c->present) a.classes.push_back(*c);
  }
  std::stable_sort(a.classes.begin(), a.classes.end(),
                   [](const ClassEvidence& x, const ClassEvidence& y) { return x.share > y.share; });
  a.label = a.classes.empty() ? AlignmentLabel::Unaligned : a.classes.front().label;
}

// The image level's none floor: no structured difference to speak of.
void noneFloor(Alignment& a, const AlignmentOptions& options) {
  if (!(a.relativeRms >= options.noneRelativeRms)) a.label = AlignmentLabel::None, a.classes.clear();
}

// Everything but the line tests (done for all channels together) for one
// SD, restricted to `counted`.
// The parts of the geometry that the image-level and blob tests read, the
// latter cut to the blob's box.
struct Frame {
  cv::Mat region, rimDistance;
  std::vector<cv::Mat> dataPatterns;  // the projected edges drawn, the checkerboard's squares
  BoundaryDepth depth;
  std::vector<bool> edgeRows, edgeColumns;
};

Frame frame(const AlignmentGeometry& g, const cv::Rect& box) {
  std::vector<cv::Mat> patterns{g.edgeLines(box)};
  if (!g.squares.empty()) patterns.push_back(g.squares(box));
  return {g.region(box).clone(),
          g.rimDistance(box),
          patterns,
          g.depth.crop(box),
          std::vector<bool>(g.edgeRows.begin() + box.y, g.edgeRows.begin() + box.y + box.height),
          std::vector<bool>(g.edgeColumns.begin() + box.x, g.edgeColumns.begin() + box.x + box.width)};
}

// a.rowsColumns is already set (the rows and columns are compared with those
// around them, beyond a blob).
// `motionFromZ`: the phase z from which the depth-shell motion null is taken;
// `motions`: its table over `counted`, shared by the channels (none: built
// per call).
void otherClasses(Alignment& a, const cv::Mat& sd, const cv::Mat& counted, const Frame& f, bool perspective, double total,
                  const AlignmentOptions& options, double motionFromZ, const DepthShellMotions* motions = nullptr) {
  const cv::Mat absSD = cv::abs(sd);
  const BoundaryDepth& depth = f.depth;
  a.depthShells = depthShellEvidence(sd, counted, depth, perspective, f.dataPatterns, motionFromZ, motions);
  // The class is carried by the stronger of its two sub-tests that would be
  // present on their own (rows that stand out but explain no |SD| must not
  // hide depth shells that do), else by the stronger; z corrected for both.
  const double rowsShare = rowColumnShare(a.rowsColumns, absSD, counted, total),
               shellShare = depthShare(a.depthShells, absSD, counted, depth, total);
  const auto passes = [&](double z, double share) { return z >= options.zThreshold && share >= options.minShare; };
  const bool rowsPass = passes(a.rowsColumns.z, rowsShare), shellsPass = passes(a.depthShells.z, shellShare);
  a.viewByRows = rowsPass != shellsPass ? rowsPass : a.rowsColumns.z >= a.depthShells.z;
  const double pView = std::min(1.0, 2.0 * pOfZ(a.viewByRows ? a.rowsColumns.z : a.depthShells.z));
  a.view.label = AlignmentLabel::View;
  a.view.z = zOfP(pView);
  a.view.confidence = 1.0 - pView;
  a.view.share = a.viewByRows ? rowsShare : shellShare;
  a.rim = rimEvidence(absSD, counted, f.rimDistance);
  const LineEvidence& cb = a.checkerboardLines;
  const double zChecker = strongest(cb);
  const double pBackground = std::min(1.0, 7.0 * pOfZ(std::max(a.rim.z, zChecker)));
  a.background.label = AlignmentLabel::Background;
  a.background.z = zOfP(pBackground);
  a.background.confidence = 1.0 - pBackground;
  a.background.share = a.rim.z >= zChecker ? std::clamp(a.rim.excess / std::max(total, 1e-300), 0.0, 1.0)
                                           : lineShare(cb, total);
  decide(a, options);
}

// The cells of a SegmentIndex that a box of pixel coordinates meets.
cv::Rect cellRange(const SegmentIndex& index, double x0, double y0, double x1, double y1) {
  const auto cell = [](double v, int count) { return std::clamp(int(std::floor(v / SegmentIndex::kCellPx)), 0, count - 1); };
  const int cx0 = cell(x0, index.cols), cy0 = cell(y0, index.rows), cx1 = cell(x1, index.cols), cy1 = cell(y1, index.rows);
  return {cx0, cy0, cx1 - cx0 + 1, cy1 - cy0 + 1};
}

SegmentIndex segmentIndex(const ImageSegments& lines, cv::Size size) {
  SegmentIndex index;
  index.cols = size.width / SegmentIndex::kCellPx + 1, index.rows = size.height / SegmentIndex::kCellPx + 1;
  index.cells.resize(size_t(index.cols * index.rows));
  for (size_t l = 0; l < lines.size(); ++l) {
    const ImageSegment& s = lines[l];
    const cv::Rect r = cellRange(index, std::min(s.a.x, s.b.x), std::min(s.a.y, s.b.y), std::max(s.a.x, s.b.x),
                                 std::max(s.a.y, s.b.y));
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) index.cells[size_t(y * index.cols + x)].push_back(uint32_t(l));
  }
  return index;
}

// The lines whose bounding boxes meet `box`, translated by -box.tl().
ImageSegments linesNear(const ImageSegments& lines, const SegmentIndex& index, const cv::Rect& box) {
  // A bit per line: each once, in index order (a line meets many cells).
  std::vector<uint64_t> near((lines.size() + 63) / 64, 0);
  const cv::Rect r = cellRange(index, box.x, box.y, box.x + box.width, box.y + box.height);
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x)
      for (uint32_t l : index.cells[size_t(y * index.cols + x)]) near[l >> 6] |= uint64_t(1) << (l & 63);
  ImageSegments out;
  const glm::dvec2 origin(box.x, box.y);
  for (size_t w = 0; w < near.size(); ++w)
    for (uint64_t bits = near[w]; bits != 0; bits &= bits - 1) {
      const size_t l = 64 * w + size_t(std::countr_zero(bits));
      out.push_back({lines[l].a - origin, lines[l].b - origin});
    }
  return out;
}

// A class's verdict and its tests' details in one object.
nlohmann::json classJson(const ClassEvidence& c, const nlohmann::json& details) {
  nlohmann::json j = details;
  j["z"] = c.z, j["confidence"] = c.confidence, j["share"] = c.share, j["present"] = c.present;
  return j;
}

nlohmann::json linesJson(const LineEvidence& e) {
  return {{"lines", e.lines},
          {"samples", e.samples},
          {"kink", {{"contrast", e.kink.contrast}, {"z", e.kink.z}, {"z_sparse", e.kink.sparseZ}, {"z_motion", e.kink.motionZ}}},
          {"step", {{"contrast", e.step.contrast}, {"z", e.step.z}, {"z_sparse", e.step.sparseZ}, {"z_motion", e.step.motionZ}}}};
}

// The colour channel whose evidence poolColourChannels took, or the
// channel's own (-1).
nlohmann::json channelName(int colour) {
  static constexpr const char* kColours[] = {"R", "G", "B"};
  return colour >= 0 && colour < 3 ? nlohmann::json(kColours[colour]) : nlohmann::json("own");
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

AlignmentGeometry alignmentGeometry(const Spec& spec, const std::vector<Volume>& volumes, const cv::Mat& nonBackground) {
  CV_Assert(nonBackground.type() == CV_8U && nonBackground.cols == spec.image.width &&
            nonBackground.rows == spec.image.height);
  const Camera camera(spec.view, spec.image);
  const cv::Size size(spec.image.width, spec.image.height);
  AlignmentGeometry g;
  g.perspective = camera.perspective();
  g.region = nonBackground != 0;
  // Five independent tasks, taken by the cores as they come free (nested
  // parallel_for_ calls run serially in each): the edges, the breakpoint
  // cells' and the varying cells' edges (a pass over the tets each), the
  // iso-contours, the boundary depth, the background's and the silhouette's
  // geometry.
  cv::parallel_for_(cv::Range(0, 5), [&](const cv::Range& range) {
    for (int task = range.start; task < range.end; ++task)
      if (task == 0) {
        g.edges = projectedEdgeSegments(camera, volumes);
        g.edgeLines = drawSegments(g.edges, size.width, size.height);
        g.edgeRows = axisLines(g.edges, 1, g.region);
        g.edgeColumns = axisLines(g.edges, 0, g.region);
        g.edgeIndex = segmentIndex(g.edges, size);
        g.gridCoverage = localCoverage(g.edgeLines, g.region);
      } else if (task == 1) {
        g.breakpointEdges = breakpointCellEdgeSegments(camera, volumes, transferBreakpoints(spec.transfer_function));
        g.varyingEdges = varyingCellEdgeSegments(camera, volumes, spec.transfer_function, kVaryingCellSamples,
                                                 kVaryingCellWidthPx);
      } else if (task == 2) {
        g.isoContours = isoContourSegments(camera, volumes, transferBreakpoints(spec.transfer_function));
        g.isoIndex = segmentIndex(g.isoContours, size);
        g.tfCoverage = localCoverage(drawSegments(g.isoContours, size.width, size.height), g.region);
      } else if (task == 3) {
        g.depth = boundaryDepth(camera, volumes);
        addVisibilityPeaks(g.depth, camera, volumes, spec.transfer_function);
      } else {
        g.checkerboard = checkerboardEdgeSegments(spec.background, size.width, size.height);
        g.checkerboardIndex = segmentIndex(g.checkerboard, size);
        if (spec.background.type == BackgroundType::Checkerboard) {
          g.squares = cv::Mat::zeros(size, CV_8U);
          const glm::dvec3 first = backgroundColor(spec.background, 0, 0);
          for (int j = 0; j < size.height; ++j)
            for (int i = 0; i < size.width; ++i)
              if (backgroundColor(spec.background, i, j) != first) g.squares.at<uint8_t>(j, i) = 255;
        }
        g.silhouette = silhouetteLines(g.region);
        // Distance to the background; the image border is not background.
        cv::Mat padded;
        cv::copyMakeBorder(g.region, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(255));
        cv::distanceTransform(padded, padded, cv::DIST_L2, cv::DIST_MASK_PRECISE);
        g.rimDistance = padded(cv::Rect(1, 1, g.region.cols, g.region.rows)).clone();
      }
  }, 5);
  return g;
}

std::vector<Alignment> classifyAlignment(const std::vector<cv::Mat>& sd, const AlignmentGeometry& g,
                                         const std::vector<double>& benchmarkRms, const AlignmentOptions& options) {
  CV_Assert(sd.size() == benchmarkRms.size());
  for (const cv::Mat& m : sd) CV_Assert(m.type() == CV_32F && m.size() == g.region.size());
  std::vector<Alignment> out(sd.size());
  const int64_t n = cv::countNonZero(g.region);
  if (n == 0) return out;
  const Frame whole = frame(g, cv::Rect(0, 0, g.region.cols, g.region.rows));
  const std::vector<LineEvidence> grid = lineEvidence(sd, g.region, g.region, g.edges, options.lines);
  // The breakpoint cells' edges measured on at most a quarter of all edges'
  // sample points (one line in k beyond, as for all edges): SPX and the cube
  // at 512^2 keep all of theirs (70k and 125k counted), the blunt fin (211k
  // counted of more drawn) a subset, while at 1024^2 an 8-point table over the
  // 257k-tet cube would add 575k to all edges' 839k (docs/alignment.md, "Time").
  LineEvidenceOptions cellLines = options.lines;
  cellLines.maxSamples = options.lines.maxSamples / 4;
  const std::vector<LineEvidence> cells =
      g.breakpointEdges.empty() ? std::vector<LineEvidence>(sd.size())
                                : lineEvidence(sd, g.region, g.region, g.breakpointEdges, cellLines);
  // The varying cells' edges are few by construction (kVaryingCellSamples)
  // and go without the motion test, for time: their kinks show in the sparse
  // test (the blunt fin's average at 512^2, docs/alignment.md).
  LineEvidenceOptions varyingLines = options.lines;
  varyingLines.motionSamples = 0;
  const std::vector<LineEvidence> varying =
      g.varyingEdges.empty() ? std::vector<LineEvidence>(sd.size())
                             : lineEvidence(sd, g.region, g.region, g.varyingEdges, varyingLines);
  const std::vector<LineEvidence> tf = lineEvidence(sd, g.region, g.region, g.isoContours, options.lines);
  const std::vector<LineEvidence> checker =
      g.checkerboard.empty() ? std::vector<LineEvidence>(sd.size())
                             : lineEvidence(sd, g.region, g.region, g.checkerboard, options.lines);
  const DepthShellMotions motions(g.region);
  // The channels in parallel: each fills its own result.
  cv::parallel_for_(cv::Range(0, int(sd.size())), [&](const cv::Range& range) {
    for (size_t c = size_t(range.start); c < size_t(range.end); ++c) {
      Alignment& a = out[c];
      const double rms = cv::norm(sd[c], cv::NORM_L2, g.region) / std::sqrt(double(n));
      a.relativeRms = benchmarkRms[c] > 0.0 ? rms / benchmarkRms[c] : (rms > 0.0 ? HUGE_VAL : 0.0);
      a.gridLines = grid[c], a.breakpointCellLines = cells[c], a.varyingCellLines = varying[c];
      a.tfLines = tf[c], a.checkerboardLines = checker[c];
      const cv::Mat absSD = cv::abs(sd[c]);
      const double total = sumOver(absSD, g.region);
      a.gridCoverage = weightedCoverage(g.gridCoverage, absSD, g.region);
      a.tfCoverage = weightedCoverage(g.tfCoverage, absSD, g.region);
      gridClass(a, total);
      a.tf = lineClass(AlignmentLabel::Tf, a.tfLines, lineShare(a.tfLines, total));
      a.rowsColumns = rowColumnEvidence(sd[c], g.region, g.region, whole.edgeRows, whole.edgeColumns);
      // The motion null from a phase z of 3, or the threshold where that is
      // lower: below the threshold it decides nothing, but from 3 up the view
      // z reported is the checked one (from the threshold alone, phase z of
      // 3-5 that the motions reject would be reported: the Gaussian cube's
      // gouraud G channel at 512^2, view z 0 -> 4.2).
      otherClasses(a, sd[c], g.region, whole, g.perspective, total, options, std::min(3.0, options.zThreshold),
                   &motions);
      noneFloor(a, options);
    }
  }, double(sd.size()));
  return out;
}

void poolColourChannels(Alignment& combined, const std::vector<const Alignment*>& colours,
                        const AlignmentOptions& options) {
  const double channels = double(colours.size() + 1);
  const auto pool = [&](ClassEvidence Alignment::*cls, int& from) {
    // p of the best of the four, each already corrected for its own tests;
    // the best of those that are present after the correction, if any (a
    // channel whose z explains no |SD| must not hide one that does).
    const auto corrected = [&](const ClassEvidence& e) { return zOfP(std::min(1.0, channels * pOfZ(e.z))); };
    const auto present = [&](const ClassEvidence& e) {
      return corrected(e) >= options.zThreshold && e.share >= options.minShare;
    };
    const Alignment* best = &combined;
    from = -1;
    for (size_t c = 0; c < colours.size(); ++c) {
      const ClassEvidence &x = colours[c]->*cls, &b = best->*cls;
      if (present(x) != present(b) ? present(x) : x.z > b.z) best = colours[c], from = int(c);
    }
    ClassEvidence e = best->*cls;
    const double p = std::min(1.0, channels * pOfZ(e.z));
    e.z = zOfP(p);
    e.confidence = 1.0 - p;
    combined.*cls = e;
  };
  pool(&Alignment::grid, combined.gridChannel);
  pool(&Alignment::tf, combined.tfChannel);
  pool(&Alignment::view, combined.viewChannel);
  decide(combined, options);
  noneFloor(combined, options);
}

namespace {

// Blob label k + 1's tests (b: the box of its pixels).
Alignment classifyBlob(const cv::Mat& sd, const cv::Mat& labels, int k, const cv::Rect& b, const AlignmentGeometry& g,
                       const AlignmentOptions& options) {
  const cv::Rect all(0, 0, sd.cols, sd.rows);
  // No motion null for blobs: its 32 re-samplings of every blob's lines were
  // nearly all of the stage's time (hundreds of listed blobs at 512^2 and
  // more; docs/alignment.md, "Time"). A blob's line tests are the diffuse
  // and sparse ones, which need no re-sampling.
  LineEvidenceOptions blobLines = options.lines;
  blobLines.motionSamples = 0;
  // The blob and what its line reads reach around it.
  constexpr int kMargin = 8;
  const cv::Rect box = cv::Rect(b.x - kMargin, b.y - kMargin, b.width + 2 * kMargin, b.height + 2 * kMargin) & all;
  const cv::Mat blob = labels(box) == (k + 1);
  const cv::Mat blobSD = sd(box).clone(), region = g.region(box);
  const std::vector<cv::Mat> one{blobSD};
  Alignment a;
  a.gridLines = lineEvidence(one, region, blob, linesNear(g.edges, g.edgeIndex, box), blobLines)[0];
  a.tfLines = lineEvidence(one, region, blob, linesNear(g.isoContours, g.isoIndex, box), blobLines)[0];
  if (!g.checkerboard.empty())
    a.checkerboardLines =
        lineEvidence(one, region, blob, linesNear(g.checkerboard, g.checkerboardIndex, box), blobLines)[0];
  const cv::Mat absSD = cv::abs(blobSD);
  const double total = sumOver(absSD, blob);
  a.gridCoverage = weightedCoverage(g.gridCoverage(box), absSD, blob);
  a.tfCoverage = weightedCoverage(g.tfCoverage(box), absSD, blob);
  gridClass(a, total);
  a.tf = lineClass(AlignmentLabel::Tf, a.tfLines, lineShare(a.tfLines, total));
  // A blob's rows and columns against those around it: the blob's box and
  // 24 px more each way (a row that is the blob stands out of them).
  constexpr int kAround = 24;
  const cv::Rect around =
      cv::Rect(b.x - kAround, b.y - kAround, b.width + 2 * kAround, b.height + 2 * kAround) & all;
  const Frame aroundFrame = frame(g, around);
  a.rowsColumns = rowColumnEvidence(sd(around), aroundFrame.region, aroundFrame.region, aroundFrame.edgeRows,
                                    aroundFrame.edgeColumns);
  // Shifted to the blob's box, whose rows and columns the share counts.
  for (int& r : a.rowsColumns.rows) r += around.y - box.y;
  for (int& c : a.rowsColumns.columns) c += around.x - box.x;
  std::erase_if(a.rowsColumns.rows, [&](int r) { return r < 0 || r >= box.height; });
  std::erase_if(a.rowsColumns.columns, [&](int c) { return c < 0 || c >= box.width; });
  // Of a blob only the label is reported: the motion null where it can
  // decide it, from the threshold up.
  otherClasses(a, blobSD, blob, frame(g, box), g.perspective, total, options, options.zThreshold);
  return a;
}

}  // namespace

std::vector<Alignment> classifyBlobs(const cv::Mat& sd, const cv::Mat& labels, int blobCount, const AlignmentGeometry& g,
                                     const AlignmentOptions& options) {
  return classifyBlobs({{sd, labels, blobCount}}, g, options)[0];
}

std::vector<std::vector<Alignment>> classifyBlobs(const std::vector<LabelledBlobs>& images,
                                                  const AlignmentGeometry& g, const AlignmentOptions& options) {
  // Each image's blobs' boxes (images in parallel), then every blob of every
  // image as one task each, taken by the cores as they come free: a level's
  // few large blobs no longer leave a core idle until the next level.
  std::vector<std::vector<cv::Rect>> boxes(images.size());
  std::vector<std::vector<bool>> seen(images.size());
  for (const LabelledBlobs& image : images)
    CV_Assert(image.sd.type() == CV_32F && image.labels.type() == CV_32S && image.labels.size() == image.sd.size() &&
              image.sd.size() == g.region.size() && image.blobCount >= 0);
  cv::parallel_for_(cv::Range(0, int(images.size())), [&](const cv::Range& range) {
    for (size_t m = size_t(range.start); m < size_t(range.end); ++m) {
      const cv::Mat& labels = images[m].labels;
      const int blobCount = images[m].blobCount;
      boxes[m].resize(size_t(blobCount));
      seen[m].assign(size_t(blobCount), false);
      for (int j = 0; j < labels.rows; ++j) {
        const int32_t* l = labels.ptr<int32_t>(j);
        for (int i = 0; i < labels.cols; ++i) {
          const int32_t k = l[i] - 1;
          if (k < 0 || k >= blobCount) continue;
          const cv::Rect pixel(i, j, 1, 1);
          boxes[m][size_t(k)] = seen[m][size_t(k)] ? (boxes[m][size_t(k)] | pixel) : pixel;
          seen[m][size_t(k)] = true;
        }
      }
    }
  });
  std::vector<std::vector<Alignment>> result(images.size());
  std::vector<std::pair<size_t, int>> blobs;  // (image, label - 1); an empty label (a dropped speck) stays none
  for (size_t m = 0; m < images.size(); ++m) {
    result[m].resize(size_t(images[m].blobCount));
    for (int k = 0; k < images[m].blobCount; ++k)
      if (seen[m][size_t(k)]) blobs.push_back({m, k});
  }
  // The largest boxes first, so that the last tasks are small ones.
  std::stable_sort(blobs.begin(), blobs.end(), [&](const auto& x, const auto& y) {
    return boxes[x.first][size_t(x.second)].area() > boxes[y.first][size_t(y.second)].area();
  });
  cv::parallel_for_(cv::Range(0, int(blobs.size())), [&](const cv::Range& range) {
    for (int t = range.start; t < range.end; ++t) {
      const auto [m, k] = blobs[size_t(t)];
      result[m][size_t(k)] = classifyBlob(images[m].sd, images[m].labels, k, boxes[m][size_t(k)], g, options);
    }
  }, double(blobs.size()));
  return result;
}

nlohmann::json toJson(const Alignment& a) {
  nlohmann::json classes = nlohmann::json::array();
  for (const ClassEvidence& c : a.classes)
    classes.push_back({{"label", toString(c.label)}, {"confidence", c.confidence}, {"share", c.share}});
  nlohmann::json rows = a.rowsColumns.rows, columns = a.rowsColumns.columns;
  const nlohmann::json view = {
      {"carried_by", a.viewByRows ? "rows_columns" : "depth_shells"},
      {"rows_columns", {{"z", a.rowsColumns.z}, {"rows", rows}, {"columns", columns}}},
      {"depth_shells",
       {{"z", a.depthShells.z}, {"z_phase", a.depthShells.zPhase}, {"z_motion", a.depthShells.zMotion},
        {"field", a.depthShells.field}, {"step", a.depthShells.stepWorld}, {"period_px", a.depthShells.periodPx},
        {"amplitude", a.depthShells.amplitude}}}};
  const nlohmann::json background = {{"rim", {{"z", a.rim.z}, {"contrast", a.rim.contrast}}},
                                     {"checkerboard", linesJson(a.checkerboardLines)}};
  return {{"label", toString(a.label)},
          {"classes", classes},
          {"coverage", {{"grid", a.gridCoverage}, {"tf", a.tfCoverage}}},
          {"relative_rms", std::isfinite(a.relativeRms) ? nlohmann::json(a.relativeRms) : nlohmann::json()},
          {"evidence",
           {{"grid", classJson(a.grid, [&] {
              nlohmann::json j = linesJson(a.gridLines);
              j["breakpoint_cells"] = linesJson(a.breakpointCellLines);
              j["varying_cells"] = linesJson(a.varyingCellLines);
              using Set = Alignment::GridLines;
              j["lines_deciding"] = a.gridLinesDeciding == Set::BreakpointCells ? "breakpoint_cells"
                                    : a.gridLinesDeciding == Set::VaryingCells  ? "varying_cells"
                                                                                : "edges";
              j["channel_deciding"] = channelName(a.gridChannel);
              return j;
            }())},
            {"tf", classJson(a.tf, [&] {
              nlohmann::json j = linesJson(a.tfLines);
              j["channel_deciding"] = channelName(a.tfChannel);
              return j;
            }())},
            {"view", classJson(a.view, [&] {
              nlohmann::json j = view;
              j["channel_deciding"] = channelName(a.viewChannel);
              return j;
            }())},
            {"background", classJson(a.background, background)}}}};
}

}  // namespace vkvr::harness
