#include "visibility_peak.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include "exact/lattice_walk.h"
#include "transfer/transfer_function.h"

namespace vkvr::harness {
namespace {

// Extinction as a table over the lattices' scalar range: the peak is a
// reference depth, and a lookup is what makes eight samples a cell cheap.
class ExtinctionTable {
 public:
  static constexpr int kEntries = 4096;
  ExtinctionTable(const TransferFunctionSpec& spec, double lo, double hi)
      : lo_(lo), scale_(hi > lo ? (kEntries - 1) / (hi - lo) : 0.0) {
    const TransferFunction tf(spec);
    for (int k = 0; k < kEntries; ++k) {
      const double s = scale_ > 0.0 ? lo + k / scale_ : lo;
      tau_[size_t(k)] = std::max(0.0, tf.evaluate(s).extinction);
      max_ = std::max(max_, tau_[size_t(k)]);
    }
    for (const TransferPoint& p : spec.points) points_.push_back({p.s, std::max(0.0, p.extinction)});
  }
  // At least the largest extinction over scalars in [a, b]: the table at both
  // ends and the entries between (a piecewise linear function peaks at one).
  double maxOver(double a, double b) const {
    double m = std::max((*this)(a), (*this)(b));
    auto it = std::lower_bound(points_.begin(), points_.end(), a, [](const auto& p, double s) { return p.first < s; });
    for (; it != points_.end() && it->first <= b; ++it) m = std::max(m, it->second);
    return m;
  }
  double operator()(double s) const {
    const double x = std::clamp((s - lo_) * scale_, 0.0, double(kEntries - 1));
    const int k = std::min(int(x), kEntries - 2);
    return tau_[size_t(k)] + (x - k) * (tau_[size_t(k) + 1] - tau_[size_t(k)]);
  }
  double max() const { return max_; }

 private:
  double lo_, scale_, max_ = 0.0;
  std::array<double, kEntries> tau_{};
  std::vector<std::pair<double, double>> points_;  // (s, extinction), ascending
};

double trilinear(const std::array<double, 8>& c, const glm::dvec3& u) {
  const double x00 = c[0] + u.x * (c[1] - c[0]), x10 = c[2] + u.x * (c[3] - c[2]);
  const double x01 = c[4] + u.x * (c[5] - c[4]), x11 = c[6] + u.x * (c[7] - c[6]);
  const double y0 = x00 + u.y * (x10 - x00), y1 = x01 + u.y * (x11 - x01);
  return y0 + u.z * (y1 - y0);
}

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
  std::vector<const Volume*> lattices;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const Volume& v : volumes)
    if (v.trilinear() && !v.scalar.empty()) {
      lattices.push_back(&v);
      const auto [mn, mx] = std::minmax_element(v.scalar.begin(), v.scalar.end());
      lo = std::min(lo, *mn), hi = std::max(hi, *mx);
    }
  if (lattices.empty()) return;
  const ExtinctionTable tau(transferFunction, lo, hi);
  if (!(tau.max() > 0.0)) return;
  const std::vector<uint8_t> noneClear;
  std::vector<LatticeWalker> walkers;
  walkers.reserve(lattices.size());
  for (const Volume* v : lattices) walkers.emplace_back(*v, noneClear);

  constexpr int kSamples = 8;  // per cell crossed
  // The ray parameter of the peak of tau T along ray, NaN where there is none
  // inside the volume.
  const auto peakDistance = [&](const Ray& ray) {
    LatticeSegment seg;
    Peak peak;
    for (size_t l = 0; l < lattices.size(); ++l) {
      const Volume& v = *lattices[l];
      const LatticeWalker& walker = walkers[l];
      const int64_t nx = v.lattice->dims[0], nxy = nx * v.lattice->dims[1];
      LatticeWalker::Walk walk;
      if (!walker.start(ray, walk)) continue;
      double opticalDepth = 0.0;
      while (walker.next(walk, seg)) {
        // Nothing ahead can beat the peak (once its neighbour after it is read).
        if (!peak.wantAfter && tau.max() * std::exp(-opticalDepth) <= peak.value) break;
        walker.locate(walk, seg);
        std::array<double, 8> c;
        if (v.location == FieldLocation::Cell) {
          c.fill(v.scalar[size_t(seg.index)]);
        } else {
          const int64_t base = seg.cell.x + nx * seg.cell.y + nxy * seg.cell.z;
          for (int k = 0; k < 8; ++k) c[size_t(k)] = v.scalar[size_t(base + (k & 1) + nx * ((k >> 1) & 1) + nxy * (k >> 2))];
        }
        const double length = seg.tBack - seg.tFront;
        const auto [cLo, cHi] = std::minmax_element(c.begin(), c.end());  // bound the cell's scalars
        if (!peak.wantAfter && tau.maxOver(*cLo, *cHi) * std::exp(-opticalDepth) <= peak.value) {
          // Nothing in this cell can beat the peak: only its optical depth, by the trapezoid.
          const double back = tau(trilinear(c, seg.exit));
          opticalDepth += 0.5 * length * (tau(trilinear(c, seg.entry)) + back);
          peak.tPrevious = seg.tBack, peak.vPrevious = back * std::exp(-opticalDepth);  // the next best's neighbour
          continue;
        }
        const double dt = length / kSamples;
        for (int k = 0; k < kSamples; ++k) {
          const double f = (k + 0.5) / kSamples;
          const double e = tau(trilinear(c, seg.entry + f * (seg.exit - seg.entry)));
          peak.add(seg.tFront + f * length, e * std::exp(-(opticalDepth + 0.5 * e * dt)));
          opticalDepth += e * dt;
        }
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
