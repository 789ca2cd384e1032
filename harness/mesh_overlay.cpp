#include "mesh_overlay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "transfer/transfer_function.h"

namespace vkvr::harness {
namespace {

constexpr int kShift = 4;  // cv::line sub-pixel bits: endpoints to 1/16 pixel
constexpr double kScale = 1 << kShift;

// A tet's six edges as pairs of its corner indices.
constexpr int kTetEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

// One 64-bit key per edge of vertices a and b, smaller vertex first, so an
// edge listed by each tet around it gives one key.
uint64_t edgeKey(int32_t a, int32_t b) {
  const auto [lo, hi] = std::minmax(a, b);
  return uint64_t(uint32_t(lo)) << 32 | uint32_t(hi);
}

// The smallest and largest corner scalar of a tet of vertex data.
std::pair<double, double> scalarRange(const Volume& volume, const std::array<int32_t, 4>& tet) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const int32_t k : tet) lo = std::min(lo, double(volume.scalar[size_t(k)])), hi = std::max(hi, double(volume.scalar[size_t(k)]));
  return {lo, hi};
}

// Liang-Barsky clip of the 2D segment a-b to [lo, hi]^2 per axis; false when
// nothing is left. Keeps cv::line's fixed-point coordinates from overflowing.
bool clip2d(glm::dvec2& a, glm::dvec2& b, const glm::dvec2& lo, const glm::dvec2& hi) {
  double t0 = 0.0, t1 = 1.0;
  const glm::dvec2 d = b - a;
  for (int axis = 0; axis < 2; ++axis) {
    const double p[2] = {-d[axis], d[axis]};
    const double q[2] = {a[axis] - lo[axis], hi[axis] - a[axis]};
    for (int k = 0; k < 2; ++k) {
      if (p[k] == 0.0) {
        if (q[k] < 0.0) return false;
        continue;
      }
      const double r = q[k] / p[k];
      if (p[k] < 0.0) t0 = std::max(t0, r);
      else t1 = std::min(t1, r);
    }
  }
  if (t0 > t1) return false;
  const glm::dvec2 a0 = a;
  a = a0 + t0 * d;
  b = a0 + t1 * d;
  return true;
}

// The world-space segment p-q projected to stored-pixel coordinates, clipped
// to depth [near, far] first (so that perspective never projects points
// behind the eye) and then to a margin around the image; false when nothing
// is left. Oriented canonically, so that a segment given from either end (an
// edge of two faces, say) comes out the same.
bool projectWorldSegment(const Camera& camera, glm::dvec3 p, glm::dvec3 q, ImageSegment& out) {
  const double near = camera.view().near, far = camera.view().far;
  double dp = camera.depth(p), dq = camera.depth(q);
  auto clipDepth = [&](double limit, bool keepAbove) {
    const bool pIn = keepAbove ? dp >= limit : dp <= limit;
    const bool qIn = keepAbove ? dq >= limit : dq <= limit;
    if (!pIn && !qIn) return false;
    if (pIn != qIn) {
      const double t = (limit - dp) / (dq - dp);
      const glm::dvec3 x = p + t * (q - p);
      if (pIn) q = x, dq = limit;
      else p = x, dp = limit;
    }
    return true;
  };
  if (!clipDepth(near, true) || !clipDepth(far, false)) return false;
  glm::dvec2 a = storedPixel(camera, camera.project(p));
  glm::dvec2 b = storedPixel(camera, camera.project(q));
  if (!clip2d(a, b, {-2.0, -2.0}, {camera.width() + 1.0, camera.height() + 1.0})) return false;
  if (b.x < a.x || (b.x == a.x && b.y < a.y)) std::swap(a, b);
  out = {a, b};
  return true;
}

// Ascending order of 64-bit keys by a least-significant-digit radix sort, 16
// bits a pass, over the digits the largest key has: std::sort's order, in a
// few passes over the millions of edge keys of a large mesh (their sort was
// 3 % of the alignment stage at 1024^2 on 257k tets).
void radixSort(std::vector<uint64_t>& keys) {
  if (keys.empty()) return;
  const uint64_t top = *std::max_element(keys.begin(), keys.end());
  std::vector<uint64_t> sorted(keys.size());
  std::vector<size_t> start(size_t(1) << 16);
  for (int shift = 0; shift < 64 && (top >> shift) != 0; shift += 16) {
    std::fill(start.begin(), start.end(), 0);
    for (const uint64_t k : keys) ++start[(k >> shift) & 0xffff];
    size_t at = 0;
    for (size_t& s : start) at += std::exchange(s, at);
    for (const uint64_t k : keys) sorted[start[(k >> shift) & 0xffff]++] = k;
    keys.swap(sorted);
  }
}

void addWorldSegment(ImageSegments& segments, const Camera& camera, const glm::dvec3& p, const glm::dvec3& q) {
  ImageSegment s;
  if (projectWorldSegment(camera, p, q, s)) segments.push_back(s);
}

}  // namespace

glm::dvec2 storedPixel(const Camera& camera, const glm::dvec3& projected) {
  const double o = camera.sampleOffset();
  const double row = camera.bottomLeftOrigin() ? camera.height() - projected.y : projected.y;
  return {projected.x - o, row - o};
}

namespace {

// The edges of the tets `keep` accepts (every tet: none given), each once:
// shared edges are listed by every tet around them. One 64-bit key per edge
// (smaller vertex first) sorts much faster than pairs.
template <typename Keep>
void addTetEdges(ImageSegments& segments, const Camera& camera, const Volume& volume, const Keep& keep) {
  std::vector<uint64_t> edges;
  edges.reserve(volume.mesh.tets.size() * 6);
  for (const auto& tet : volume.mesh.tets) {
    if (!keep(tet)) continue;
    for (const auto& e : kTetEdges) edges.push_back(edgeKey(tet[e[0]], tet[e[1]]));
  }
  radixSort(edges);
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  for (const uint64_t e : edges)
    addWorldSegment(segments, camera, volume.mesh.points[size_t(e >> 32)], volume.mesh.points[size_t(e & 0xffffffffu)]);
}

}  // namespace

ImageSegments projectedEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes) {
  ImageSegments segments;
  for (const Volume& volume : volumes) addTetEdges(segments, camera, volume, [](const auto&) { return true; });
  return segments;
}

ImageSegments breakpointCellEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                         const std::vector<double>& breakpoints) {
  ImageSegments segments;
  for (const Volume& volume : volumes) {
    if (volume.location != FieldLocation::Vertex) continue;
    // A breakpoint c lies in the tet when some corner is below it and some
    // at or above it (isoPolygon's convention): its iso-polygon crosses the tet.
    addTetEdges(segments, camera, volume, [&](const std::array<int32_t, 4>& tet) {
      const std::pair<double, double> range = scalarRange(volume, tet);  // not bound: clang 14 cannot capture bindings
      return std::any_of(breakpoints.begin(), breakpoints.end(),
                         [&](double c) { return range.first < c && c <= range.second; });
    });
  }
  return segments;
}

namespace {

// The total variation over the scalar interval [lo, hi] of extinction and of
// each channel's emission (colour times extinction): the table is linear
// between breakpoints, so the variation is that between its values at lo, hi
// and the breakpoints inside.
double opticalVariation(const TransferFunction& tf, double lo, double hi) {
  const auto properties = [&](double s) {
    const TransferSample t = tf.evaluate(s);
    return glm::dvec4(t.color * t.extinction, t.extinction);
  };
  double variation = 0.0;
  glm::dvec4 last = properties(lo);
  const auto to = [&](double s) {
    const glm::dvec4 next = properties(s);
    const glm::dvec4 d = glm::abs(next - last);
    variation += d.x + d.y + d.z + d.w;
    last = next;
  };
  for (const double b : tf.breakpoints())
    if (b > lo && b < hi) to(b);
  to(hi);
  return variation;
}

// The width of the convex hull of four image points: over the six pairs'
// directions, the extent of the points across the pair's line (largest minus
// smallest signed distance), the smallest of those. The extent across any
// direction is at least the width, and the width is attained across one of
// the hull's edges, which are among the pairs; a diagonal's points lie on
// both sides of it, hence signed distances.
double projectedWidth(const std::array<glm::dvec2, 4>& p) {
  double width = HUGE_VAL;
  for (const auto& e : kTetEdges) {
    const glm::dvec2 d = p[size_t(e[1])] - p[size_t(e[0])];
    const double length = glm::length(d);
    if (!(length > 0.0)) return 0.0;
    const glm::dvec2 normal(-d.y / length, d.x / length);
    double lo = 0.0, hi = 0.0;
    for (const glm::dvec2& q : p) {
      const double across = glm::dot(q - p[size_t(e[0])], normal);
      lo = std::min(lo, across), hi = std::max(hi, across);
    }
    width = std::min(width, hi - lo);
  }
  return width;
}

}  // namespace

ImageSegments varyingCellEdgeSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                      const TransferFunctionSpec& tfSpec, int64_t samples, double minWidthPx,
                                      std::vector<glm::dvec2>* cellCentroids) {
  const TransferFunction tf(tfSpec);
  const double near = camera.view().near, far = camera.view().far;
  // (score, volume, tet) of every tet whose properties vary.
  struct Candidate {
    double score;
    uint32_t volume, tet;
  };
  std::vector<Candidate> candidates;
  for (size_t v = 0; v < volumes.size(); ++v) {
    const Volume& volume = volumes[v];
    if (volume.location != FieldLocation::Vertex) continue;
    const auto& points = volume.mesh.points;
    for (size_t t = 0; t < volume.mesh.tets.size(); ++t) {
      const auto& tet = volume.mesh.tets[t];
      const auto [lo, hi] = scalarRange(volume, tet);
      if (!(hi > lo)) continue;
      const double variation = opticalVariation(tf, lo, hi);
      if (!(variation > 0.0)) continue;
      double longest = 0.0;
      for (size_t k = 1; k < 4; ++k)
        for (size_t m = 0; m < k; ++m)
          longest = std::max(longest, glm::length(points[size_t(tet[k])] - points[size_t(tet[m])]));
      candidates.push_back({variation * longest, uint32_t(v), uint32_t(t)});
    }
  }
  // Most varying first (ties in mesh order, so the set is reproducible),
  // taken from a heap: the budget is spent on a few hundred of them.
  const auto later = [](const Candidate& a, const Candidate& b) {
    return a.score != b.score ? a.score < b.score : std::tie(a.volume, a.tet) > std::tie(b.volume, b.tet);
  };
  std::make_heap(candidates.begin(), candidates.end(), later);
  ImageSegments segments;
  std::vector<std::vector<uint64_t>> seen(volumes.size());  // each volume's edge keys taken, sorted
  int64_t taken = 0;
  for (auto end = candidates.end(); end != candidates.begin(); --end) {
    std::pop_heap(candidates.begin(), end, later);
    const Candidate& c = end[-1];
    const Volume& volume = volumes[c.volume];
    const auto& tet = volume.mesh.tets[c.tet];
    std::array<glm::dvec2, 4> projected;
    bool inDepth = true;
    for (size_t k = 0; k < 4; ++k) {
      const glm::dvec3& p = volume.mesh.points[size_t(tet[k])];
      const double depth = camera.depth(p);
      inDepth &= depth >= near && depth <= far;
      projected[k] = storedPixel(camera, camera.project(p));
    }
    if (!inDepth || projectedWidth(projected) < minWidthPx) continue;
    const glm::dvec2 centroid = 0.25 * (projected[0] + projected[1] + projected[2] + projected[3]);
    for (const auto& e : kTetEdges) {
      const uint64_t key = edgeKey(tet[size_t(e[0])], tet[size_t(e[1])]);
      std::vector<uint64_t>& keys = seen[c.volume];
      const auto at = std::lower_bound(keys.begin(), keys.end(), key);
      if (at != keys.end() && *at == key) continue;
      keys.insert(at, key);
      ImageSegment s;
      if (!projectWorldSegment(camera, volume.mesh.points[size_t(key >> 32)], volume.mesh.points[size_t(key & 0xffffffffu)], s))
        continue;
      const int64_t n = int64_t(glm::length(s.b - s.a));
      if (taken + n > samples) return segments;
      taken += n;
      segments.push_back(s);
      if (cellCentroids) cellCentroids->push_back(centroid);
    }
  }
  return segments;
}

std::vector<double> transferBreakpoints(const TransferFunctionSpec& tf) {
  std::vector<double> s;
  for (const TransferPoint& p : tf.points) s.push_back(p.s);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

namespace {

// The iso-polygon of s = c in one tet of vertex data: its corners on the tet's
// edges, listed per face (face k: the vertices other than k), and whether the
// tet crosses c at all. Symbolic perturbation: s >= c counts as above, so a
// vertex exactly at c never yields a degenerate crossing.
struct IsoPolygon {
  bool crosses = false;
  std::array<std::array<glm::dvec3, 2>, 4> faceEdge;  // the polygon's edge on face k
  std::array<bool, 4> onFace{};                         // face k is crossed
};

IsoPolygon isoPolygon(const Volume& volume, const std::array<int32_t, 4>& tet, double c) {
  IsoPolygon poly;
  std::array<bool, 4> above;
  int nAbove = 0;
  for (int k = 0; k < 4; ++k) nAbove += (above[k] = volume.scalar[tet[k]] >= c);
  if (nAbove == 0 || nAbove == 4) return poly;
  poly.crosses = true;
  const auto& points = volume.mesh.points;
  for (int k = 0; k < 4; ++k) {
    int n = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        if (a == k || b == k || above[a] == above[b]) continue;
        const double sa = volume.scalar[tet[a]], sb = volume.scalar[tet[b]];
        const double t = (c - sa) / (sb - sa);
        poly.faceEdge[k][n++] = points[tet[a]] + t * (points[tet[b]] - points[tet[a]]);
      }
    poly.onFace[k] = n == 2;
  }
  return poly;
}

const TetTopology& topologyOf(const Volume& volume, TetTopology& built) {
  if (volume.topology.neighbor.size() == volume.mesh.tets.size()) return volume.topology;
  built = buildTopology(volume.mesh);
  return built;
}

}  // namespace

ImageSegments isoContourSegments(const Camera& camera, const std::vector<Volume>& volumes,
                                 const std::vector<double>& breakpoints) {
  ImageSegments segments;
  for (const Volume& volume : volumes) {
    const auto& points = volume.mesh.points;
    const auto& tets = volume.mesh.tets;
    TetTopology built;
    const TetTopology& topology = topologyOf(volume, built);
    if (volume.location == FieldLocation::Vertex) {
      for (size_t t = 0; t < tets.size(); ++t)
        for (double c : breakpoints) {
          const IsoPolygon poly = isoPolygon(volume, tets[t], c);
          // Each face's piece once: the neighbour across it has the same one.
          for (int k = 0; poly.crosses && k < 4; ++k)
            if (poly.onFace[k] && topology.neighbor[t][k] < int32_t(t))
              addWorldSegment(segments, camera, poly.faceEdge[k][0], poly.faceEdge[k][1]);
        }
    } else {
      for (size_t t = 0; t < tets.size(); ++t)
        for (int k = 0; k < 4; ++k) {
          const int32_t n = topology.neighbor[t][k];
          if (n < int32_t(t)) continue;  // boundary faces and each shared face once
          const double s0 = volume.scalar[t], s1 = volume.scalar[n];
          const bool straddles = std::any_of(breakpoints.begin(), breakpoints.end(),
                                             [&](double c) { return (s0 >= c) != (s1 >= c); });
          if (!straddles) continue;
          const auto face = tetFace(tets[t], k);
          for (int e = 0; e < 3; ++e) addWorldSegment(segments, camera, points[face[e]], points[face[(e + 1) % 3]]);
        }
    }
  }
  return segments;
}

cv::Mat drawSegments(const ImageSegments& segments, int width, int height) {
  cv::Mat mask = cv::Mat::zeros(height, width, CV_8U);
  for (const ImageSegment& s : segments)
    cv::line(mask, cv::Point(int(std::lround(s.a.x * kScale)), int(std::lround(s.a.y * kScale))),
             cv::Point(int(std::lround(s.b.x * kScale)), int(std::lround(s.b.y * kScale))), cv::Scalar(255), 1,
             cv::LINE_8, kShift);
  return mask;
}

cv::Mat silhouetteLines(const cv::Mat& nonBackground) {
  CV_Assert(nonBackground.type() == CV_8U);
  const cv::Mat inside = nonBackground != 0;
  cv::Mat eroded;
  // Replicated border: the image edge is not a silhouette.
  cv::erode(inside, eroded, cv::getStructuringElement(cv::MORPH_CROSS, {3, 3}), {-1, -1}, 1,
            cv::BORDER_REPLICATE);
  return inside & ~eroded;
}

ImageSegments checkerboardEdgeSegments(const BackgroundSpec& background, int width, int height) {
  ImageSegments out;
  if (background.type != BackgroundType::Checkerboard) return out;
  const double s = background.square_size;
  // Pixel i is the first of its square when floor(i / s) > floor((i - 1) / s).
  const auto firstOfSquare = [s](int i) { return i > 0 && std::floor(i / s) > std::floor((i - 1) / s); };
  for (int i = 1; i < width; ++i)
    if (firstOfSquare(i)) out.push_back({{i - 0.5, -0.5}, {i - 0.5, height - 0.5}});
  for (int j = 1; j < height; ++j)
    if (firstOfSquare(j)) out.push_back({{-0.5, j - 0.5}, {width - 0.5, j - 0.5}});
  return out;
}

cv::Mat overlayPicture(const cv::Mat& sd, const cv::Mat& faint, const cv::Mat& strong, const cv::Vec3b& colour) {
  CV_Assert(sd.type() == CV_32F && faint.type() == CV_8U && strong.type() == CV_8U && faint.size() == sd.size() &&
            strong.size() == sd.size());
  std::vector<float> magnitudes;
  for (int j = 0; j < sd.rows; ++j)
    for (int i = 0; i < sd.cols; ++i)
      if (sd.at<float>(j, i) != 0.0f) magnitudes.push_back(std::abs(sd.at<float>(j, i)));
  double scale = 0.0;
  if (!magnitudes.empty()) {
    const auto q = magnitudes.begin() + ptrdiff_t(magnitudes.size() * 99 / 100);
    std::nth_element(magnitudes.begin(), q, magnitudes.end());
    scale = *q;
  }
  cv::Mat grey;
  sd.convertTo(grey, CV_8U, scale > 0.0 ? 127.5 / scale : 0.0, 127.5);
  cv::Mat picture;
  cv::cvtColor(grey, picture, cv::COLOR_GRAY2BGR);
  for (int j = 0; j < picture.rows; ++j) {
    auto* p = picture.ptr<cv::Vec3b>(j);
    for (int i = 0; i < picture.cols; ++i)
      if (strong.at<uint8_t>(j, i)) p[i] = colour;
      else if (faint.at<uint8_t>(j, i))
        for (int c = 0; c < 3; ++c) p[i][c] = uint8_t((3 * p[i][c] + colour[c]) / 4);
  }
  return picture;
}

}  // namespace vkvr::harness
