#include "mesh_overlay.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace vkvr::harness {
namespace {

constexpr int kShift = 4;  // cv::line sub-pixel bits: endpoints to 1/16 pixel
constexpr double kScale = 1 << kShift;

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

// Draws the world-space segment p-q, clipped to depth [near, far] first so
// that perspective never projects points behind the eye.
void drawWorldSegment(cv::Mat& mask, const Camera& camera, glm::dvec3 p, glm::dvec3 q) {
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
  if (!clipDepth(near, true) || !clipDepth(far, false)) return;
  glm::dvec2 a = storedPixel(camera, camera.project(p));
  glm::dvec2 b = storedPixel(camera, camera.project(q));
  if (!clip2d(a, b, {-2.0, -2.0}, {mask.cols + 1.0, mask.rows + 1.0})) return;
  // One direction per segment, so a segment drawn from either end (an edge of
  // two faces, say) covers the same pixels.
  if (b.x < a.x || (b.x == a.x && b.y < a.y)) std::swap(a, b);
  cv::line(mask, cv::Point(int(std::lround(a.x * kScale)), int(std::lround(a.y * kScale))),
           cv::Point(int(std::lround(b.x * kScale)), int(std::lround(b.y * kScale))), cv::Scalar(255), 1,
           cv::LINE_8, kShift);
}

cv::Mat blankMask(const Camera& camera) { return cv::Mat::zeros(camera.height(), camera.width(), CV_8U); }

}  // namespace

glm::dvec2 storedPixel(const Camera& camera, const glm::dvec3& projected) {
  const double o = camera.sampleOffset();
  const double row = camera.bottomLeftOrigin() ? camera.height() - projected.y : projected.y;
  return {projected.x - o, row - o};
}

cv::Mat projectedEdgeLines(const Camera& camera, const std::vector<Volume>& volumes) {
  static constexpr int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  cv::Mat mask = blankMask(camera);
  for (const Volume& volume : volumes) {
    // Each edge once: shared edges are listed by every tet around them.
    std::vector<std::pair<int32_t, int32_t>> edges;
    edges.reserve(volume.mesh.tets.size() * 6);
    for (const auto& tet : volume.mesh.tets)
      for (const auto& e : kEdges) edges.emplace_back(std::minmax(tet[e[0]], tet[e[1]]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [a, b] : edges) drawWorldSegment(mask, camera, volume.mesh.points[a], volume.mesh.points[b]);
  }
  return mask;
}

std::vector<double> transferBreakpoints(const TransferFunctionSpec& tf) {
  std::vector<double> s;
  for (const TransferPoint& p : tf.points) s.push_back(p.s);
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

cv::Mat isoContourLines(const Camera& camera, const std::vector<Volume>& volumes,
                        const std::vector<double>& breakpoints) {
  cv::Mat mask = blankMask(camera);
  for (const Volume& volume : volumes) {
    const auto& points = volume.mesh.points;
    const auto& tets = volume.mesh.tets;
    if (volume.location == FieldLocation::Vertex) {
      for (const auto& tet : tets) {
        for (double c : breakpoints) {
          // Symbolic perturbation: s >= c counts as above, so a vertex exactly
          // at c never yields a degenerate crossing.
          std::array<bool, 4> above;
          int nAbove = 0;
          for (int k = 0; k < 4; ++k) nAbove += (above[k] = volume.scalar[tet[k]] >= c);
          if (nAbove == 0 || nAbove == 4) continue;
          for (int k = 0; k < 4; ++k) {  // face k: the vertices other than k
            std::array<glm::dvec3, 2> ends;
            int n = 0;
            for (int a = 0; a < 4; ++a)
              for (int b = a + 1; b < 4; ++b) {
                if (a == k || b == k || above[a] == above[b]) continue;
                const double sa = volume.scalar[tet[a]], sb = volume.scalar[tet[b]];
                const double t = (c - sa) / (sb - sa);
                ends[n++] = points[tet[a]] + t * (points[tet[b]] - points[tet[a]]);
              }
            if (n == 2) drawWorldSegment(mask, camera, ends[0], ends[1]);
          }
        }
      }
    } else {
      const TetTopology topology =
          volume.topology.neighbor.size() == tets.size() ? volume.topology : buildTopology(volume.mesh);
      for (size_t t = 0; t < tets.size(); ++t)
        for (int k = 0; k < 4; ++k) {
          const int32_t n = topology.neighbor[t][k];
          if (n < int32_t(t)) continue;  // boundary faces and each shared face once
          const double s0 = volume.scalar[t], s1 = volume.scalar[n];
          const bool straddles = std::any_of(breakpoints.begin(), breakpoints.end(),
                                             [&](double c) { return (s0 >= c) != (s1 >= c); });
          if (!straddles) continue;
          const auto face = tetFace(tets[t], k);
          for (int e = 0; e < 3; ++e) drawWorldSegment(mask, camera, points[face[e]], points[face[(e + 1) % 3]]);
        }
    }
  }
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

cv::Mat checkerboardEdgeLines(const BackgroundSpec& background, int width, int height) {
  cv::Mat mask = cv::Mat::zeros(height, width, CV_8U);
  if (background.type != BackgroundType::Checkerboard) return mask;
  const double s = background.square_size;
  // Pixel i is the first of its square when floor(i / s) > floor((i - 1) / s).
  auto firstOfSquare = [s](int i) { return i > 0 && std::floor(i / s) > std::floor((i - 1) / s); };
  for (int j = 0; j < height; ++j) {
    uint8_t* row = mask.ptr<uint8_t>(j);
    const bool rowEdge = firstOfSquare(j);
    for (int i = 0; i < width; ++i)
      if (rowEdge || firstOfSquare(i)) row[i] = 255;
  }
  return mask;
}

cv::Mat dilateLines(const cv::Mat& lines, int radiusPx) {
  cv::Mat out;
  cv::dilate(lines, out, cv::getStructuringElement(cv::MORPH_RECT, {2 * radiusPx + 1, 2 * radiusPx + 1}));
  return out;
}

cv::Mat overlayPicture(const cv::Mat& absStructured, const cv::Mat& edgeLines, const cv::Mat& isoLines) {
  CV_Assert(absStructured.type() == CV_32F);
  double maxValue = 0.0;
  cv::minMaxLoc(absStructured, nullptr, &maxValue);
  cv::Mat grey;
  absStructured.convertTo(grey, CV_8U, maxValue > 0.0 ? 255.0 / maxValue : 0.0);
  cv::Mat picture;
  cv::cvtColor(grey, picture, cv::COLOR_GRAY2BGR);
  // Lines are blended at half strength so the difference under them stays visible.
  auto blend = [&](const cv::Mat& lines, const cv::Vec3b& colour) {
    if (lines.empty()) return;
    for (int j = 0; j < picture.rows; ++j) {
      const uint8_t* l = lines.ptr<uint8_t>(j);
      auto* p = picture.ptr<cv::Vec3b>(j);
      for (int i = 0; i < picture.cols; ++i)
        if (l[i])
          for (int c = 0; c < 3; ++c) p[i][c] = uint8_t((p[i][c] + colour[c]) / 2);
    }
  };
  blend(edgeLines, {0, 200, 0});
  blend(isoLines, {255, 0, 255});
  return picture;
}

}  // namespace vkvr::harness
