#include "visibility_peak.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <vector>

#include "exact/lattice_walk.h"
#include "optics/bernstein.h"
#include "optics/trilinear_cell.h"
#include "transfer/transfer_function.h"

namespace vkvr::harness {
namespace {

// Extinction as a table over the lattice's scalar range (the peak is a
// reference depth; a lookup is what makes eight samples a cell affordable),
// and the table's largest value over a scalar interval, from a sparse table
// of maxima over runs of 2^k entries.
class ExtinctionTable {
 public:
  static constexpr int kEntries = 4096, kLevels = 13;  // 2^12 = kEntries
  ExtinctionTable(const TransferFunctionSpec& spec, double lo, double hi)
      : lo_(lo), scale_(hi > lo ? (kEntries - 1) / (hi - lo) : 0.0), runMax_(kLevels) {
    const TransferFunction tf(spec);
    runMax_[0].resize(kEntries);
    for (int k = 0; k < kEntries; ++k)
      runMax_[0][size_t(k)] = std::max(0.0, tf.evaluate(scale_ > 0.0 ? lo + k / scale_ : lo).extinction);
    for (int l = 1; l < kLevels; ++l) {
      const size_t run = size_t(1) << l, half = run / 2;
      for (size_t k = 0; k + run <= kEntries; ++k)
        runMax_[size_t(l)].push_back(std::max(runMax_[size_t(l) - 1][k], runMax_[size_t(l) - 1][k + half]));
    }
  }
  double operator()(double s) const {
    const double x = position(s);
    const int k = std::min(int(x), kEntries - 2);
    const std::vector<double>& t = runMax_[0];
    return t[size_t(k)] + (x - k) * (t[size_t(k) + 1] - t[size_t(k)]);
  }
  // The largest value the table's interpolant takes over [a, b]: that of an
  // entry from the one at or below a to the one at or above b.
  double maxOver(double a, double b) const {
    const int i = std::min(int(position(a)), kEntries - 1), j = std::min(int(std::ceil(position(b))), kEntries - 1);
    const int l = std::bit_width(unsigned(j - i + 1)) - 1;
    return std::max(runMax_[size_t(l)][size_t(i)], runMax_[size_t(l)][size_t(j + 1 - (1 << l))]);
  }
  double max() const { return runMax_.back()[0]; }

 private:
  double position(double s) const { return std::clamp((s - lo_) * scale_, 0.0, double(kEntries - 1)); }
  double lo_, scale_;
  std::vector<std::vector<double>> runMax_;  // [l][k]: the largest of entries k .. k + 2^l - 1
};

// The peak of tau T along one ray: the best sample and its neighbours.
struct Peak {
  double value = 0.0, t = NAN;
  double tBefore = NAN, vBefore = 0.0, tAfter = NAN, vAfter = 0.0;
  bool wantAfter = false;
  double tPrevious = NAN, vPrevious = 0.0;
  void add(double t1, double v) {
    if (wantAfter) tAfter = t1, vAfter = v, wantAfter = false;
    if (v > value) value = v, t = t1, tBefore = tPrevious, vBefore = vPrevious, tAfter = NAN, wantAfter = true;
    tPrevious = t1, vPrevious = v;
  }
  // The vertex of the parabola through the best sample and its neighbours.
  double refined() const {
    const double a = t - tBefore, b = t - tAfter, ya = value - vBefore, yb = value - vAfter;
    const double den = a * yb - b * ya;
    if (!(std::abs(den) > 0.0)) return t;
    return std::clamp(t - 0.5 * (a * a * yb - b * b * ya) / den, tBefore, tAfter);
  }
};

}  // namespace

void addVisibilityPeaks(BoundaryDepth& depth, const Camera& camera, const std::vector<Volume>& volumes,
                        const TransferFunctionSpec& transferFunction) {
  // One lattice and nothing else: the walk follows one lattice's cells, and
  // neither other volumes nor their order along the ray enter its
  // transmittance.
  if (volumes.size() != 1 || !volumes[0].trilinear() || volumes[0].scalar.empty()) return;
  const Volume& v = volumes[0];
  const auto [lo, hi] = std::minmax_element(v.scalar.begin(), v.scalar.end());
  const ExtinctionTable tau(transferFunction, *lo, *hi);
  if (!(tau.max() > 0.0)) return;
  const LatticeWalker walker(v, {});
  const int64_t nx = v.lattice->dims[0], nxy = nx * v.lattice->dims[1];

  constexpr int kSamples = 8;  // per cell crossed
  // The ray parameter of the peak of tau T along ray, NaN where there is none
  // inside the volume.
  const auto peakDistance = [&](const Ray& ray) {
    LatticeSegment seg;
    Peak peak;
    LatticeWalker::Walk walk;
    if (!walker.start(ray, walk)) return double(NAN);
    double opticalDepth = 0.0;
    while (walker.next(walk, seg)) {
      // Nothing ahead can beat the peak (once its neighbour after it is read).
      if (!peak.wantAfter && tau.max() * std::exp(-opticalDepth) <= peak.value) break;
      walker.locate(walk, seg);
      TrilinearSegment cell;
      if (v.location == FieldLocation::Cell) {
        cell.corner.fill(v.scalar[size_t(seg.index)]);
      } else {
        const int64_t base = seg.cell.x + nx * seg.cell.y + nxy * seg.cell.z;
        for (int k = 0; k < 8; ++k)
          cell.corner[size_t(k)] = v.scalar[size_t(base + (k & 1) + nx * ((k >> 1) & 1) + nxy * (k >> 2))];
      }
      cell.entry = seg.entry, cell.exit = seg.exit;
      const bernstein::Poly<double, 4> along = scalarAlong(cell);  // s along the segment, a cubic
      const double length = seg.tBack - seg.tFront, dt = length / kSamples;
      const auto [cLo, cHi] = std::minmax_element(cell.corner.begin(), cell.corner.end());  // bound the cell's scalars
      const bool beatable = peak.wantAfter || tau.maxOver(*cLo, *cHi) * std::exp(-opticalDepth) > peak.value;
      for (int k = 0; k < kSamples; ++k) {
        const double f = (k + 0.5) / kSamples;
        const double e = tau(bernstein::evaluate(along, f));
        // A cell that cannot beat the peak adds only its optical depth; its
        // last sample stays the neighbour of a best in the next cell.
        if (beatable || k == kSamples - 1) peak.add(seg.tFront + f * length, e * std::exp(-(opticalDepth + 0.5 * e * dt)));
        opticalDepth += e * dt;
      }
    }
    // A peak at the first or last sample is the boundary's (entry_depth, exit_depth), not a feature's.
    if (!(peak.value > 0.0) || !std::isfinite(peak.tBefore) || !std::isfinite(peak.tAfter)) return double(NAN);
    return peak.refined();
  };

  const int W = camera.width(), H = camera.height();
  depth.peakDepth = cv::Mat(H, W, CV_32F, cv::Scalar(NAN));
  depth.peakFromEntry = cv::Mat(H, W, CV_32F, cv::Scalar(NAN));
  cv::parallel_for_(cv::Range(0, H), [&](const cv::Range& rows) {
    for (int j = rows.start; j < rows.end; ++j)
      for (int i = 0; i < W; ++i) {
        const glm::dvec2 s = camera.samplePosition(i, j);
        const Ray ray = camera.rayThrough(s.x, s.y);
        const double t = peakDistance(ray);
        if (!std::isfinite(t)) continue;
        depth.peakDepth.at<float>(j, i) = float(camera.depth(ray.origin + t * ray.direction));
        const float entry = depth.entryDistance.empty() ? NAN : depth.entryDistance.at<float>(j, i);
        depth.peakFromEntry.at<float>(j, i) = float(t) - entry;
      }
  });
}

}  // namespace vkvr::harness
