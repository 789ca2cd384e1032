#include "cell_attribution.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "mesh_overlay.h"

namespace vkvr::harness {
namespace {

double cross(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Convex hull of up to four points (Andrew's monotone chain), counter-clockwise
// in (column, row) coordinates; collinear points dropped.
struct Hull {
  std::array<glm::dvec2, 8> p;
  size_t size = 0;
};

Hull hull(std::array<glm::dvec2, 4> p) {
  std::sort(p.begin(), p.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  Hull h;
  size_t k = 0;
  for (size_t i = 0; i < 4; ++i) {
    while (k >= 2 && cross(h.p[k - 2], h.p[k - 1], p[i]) <= 0) --k;
    h.p[k++] = p[i];
  }
  for (size_t i = 3, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h.p[k - 2], h.p[k - 1], p[i]) <= 0) --k;
    h.p[k++] = p[i];
  }
  h.size = k > 1 ? k - 1 : k;
  return h;
}

bool inside(const Hull& h, const glm::dvec2& q) {
  if (h.size < 3) return false;  // an edge-on tet covers no area
  for (size_t i = 0; i < h.size; ++i)
    if (cross(h.p[i], h.p[(i + 1) % h.size], q) < 0) return false;
  return true;
}

}  // namespace

std::vector<std::vector<CellRef>> attributeCells(const Camera& camera, const std::vector<Volume>& volumes,
                                                 const cv::Mat& labels, int blobCount) {
  return attributeCells(camera, volumes, {{labels, blobCount}})[0];
}

std::vector<std::vector<std::vector<CellRef>>> attributeCells(const Camera& camera, const std::vector<Volume>& volumes,
                                                              const std::vector<BlobLabels>& images) {
  // Per image: labelled pixels summed over rectangles (to pass over tets that
  // cover none).
  std::vector<cv::Mat> labelled(images.size());
  for (size_t m = 0; m < images.size(); ++m) {
    const cv::Mat& labels = images[m].labels;
    CV_Assert(labels.type() == CV_32S && labels.cols == camera.width() && labels.rows == camera.height());
    cv::integral(labels > 0, labelled[m], CV_32S);
  }
  // The tets of all volumes in chunks, in parallel, each chunk with its own
  // lists; concatenated and sorted at the end.
  std::vector<CellRef> all;
  for (size_t v = 0; v < volumes.size(); ++v)
    for (size_t t = 0; t < volumes[v].mesh.tets.size(); ++t) all.push_back({int32_t(v), int32_t(t)});
  // Every vertex projected once (a vertex is shared by many tets).
  std::vector<std::vector<glm::dvec3>> projected(volumes.size());
  for (size_t v = 0; v < volumes.size(); ++v) {
    const auto& points = volumes[v].mesh.points;
    projected[v].resize(points.size());
    cv::parallel_for_(cv::Range(0, int(points.size())), [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i) projected[v][size_t(i)] = camera.project(points[size_t(i)]);
    });
  }
  constexpr int kChunks = 32;
  using Lists = std::vector<std::vector<std::vector<CellRef>>>;  // [image][blob]
  std::vector<Lists> chunkLists(kChunks);
  const double near = camera.view().near, far = camera.view().far;
  const int width = camera.width(), height = camera.height();
  cv::parallel_for_(cv::Range(0, kChunks), [&](const cv::Range& range) {
    for (int chunk = range.start; chunk < range.end; ++chunk) {
      Lists& result = chunkLists[size_t(chunk)];
      // The last tet added to each blob, so that a tet covering many pixels
      // of one blob is listed once without a set per blob.
      std::vector<std::vector<CellRef>> last(images.size());
      result.resize(images.size());
      for (size_t m = 0; m < images.size(); ++m) {
        result[m].resize(static_cast<size_t>(std::max(images[m].blobCount, 0)));
        last[m].assign(result[m].size(), CellRef{-1, -1});
      }
      for (size_t c = all.size() * size_t(chunk) / kChunks; c < all.size() * size_t(chunk + 1) / kChunks; ++c) {
        const CellRef cell = all[c];
        const TetMesh& mesh = volumes[size_t(cell.volume)].mesh;
        const auto& tet = mesh.tets[size_t(cell.tet)];
        std::array<glm::dvec2, 4> p;
        bool inRange = true;
        for (int k = 0; k < 4; ++k) {
          const glm::dvec3& q = projected[size_t(cell.volume)][size_t(tet[k])];
          inRange = inRange && q.z >= near && q.z <= far;
          p[k] = storedPixel(camera, q);
        }
        if (!inRange) continue;
        const Hull h = hull(p);
        double x0 = h.p[0].x, x1 = h.p[0].x, y0 = h.p[0].y, y1 = h.p[0].y;
        for (size_t q = 0; q < h.size; ++q)
          x0 = std::min(x0, h.p[q].x), x1 = std::max(x1, h.p[q].x), y0 = std::min(y0, h.p[q].y),
          y1 = std::max(y1, h.p[q].y);
        const int i0 = std::max(0, int(std::ceil(x0))), i1 = std::min(width - 1, int(std::floor(x1)));
        const int j0 = std::max(0, int(std::ceil(y0))), j1 = std::min(height - 1, int(std::floor(y1)));
        if (i0 > i1 || j0 > j1) continue;
        for (size_t m = 0; m < images.size(); ++m) {
          const cv::Mat& sums = labelled[m];
          if (sums.at<int32_t>(j1 + 1, i1 + 1) - sums.at<int32_t>(j0, i1 + 1) - sums.at<int32_t>(j1 + 1, i0) +
                  sums.at<int32_t>(j0, i0) == 0)
            continue;
          const int blobCount = images[m].blobCount;
          for (int j = j0; j <= j1; ++j) {
            // Rows of the box with no labelled pixel are passed over.
            if (sums.at<int32_t>(j + 1, i1 + 1) - sums.at<int32_t>(j, i1 + 1) - sums.at<int32_t>(j + 1, i0) +
                    sums.at<int32_t>(j, i0) == 0)
              continue;
            const int32_t* l = images[m].labels.ptr<int32_t>(j);
            for (int i = i0; i <= i1; ++i) {
              const int32_t k = l[i] - 1;
              if (k < 0 || k >= blobCount || last[m][size_t(k)] == cell || !inside(h, {i, j})) continue;
              result[m][size_t(k)].push_back(cell);
              last[m][size_t(k)] = cell;
            }
          }
        }
      }
    }
  });
  std::vector<std::vector<std::vector<CellRef>>> result(images.size());
  for (size_t m = 0; m < images.size(); ++m) {
    result[m].resize(static_cast<size_t>(std::max(images[m].blobCount, 0)));
    for (size_t k = 0; k < result[m].size(); ++k) {
      for (const Lists& lists : chunkLists)
        result[m][k].insert(result[m][k].end(), lists[m][k].begin(), lists[m][k].end());
      std::sort(result[m][k].begin(), result[m][k].end());
    }
  }
  return result;
}

nlohmann::json cellsJson(const std::vector<CellRef>& cells, const std::vector<Volume>& volumes, size_t maxIds) {
  std::vector<int64_t> first(volumes.size(), 0);
  for (size_t v = 1; v < volumes.size(); ++v) first[v] = first[v - 1] + int64_t(volumes[v - 1].mesh.tets.size());
  nlohmann::json ids = nlohmann::json::array();
  for (size_t i = 0; i < cells.size() && i < maxIds; ++i) ids.push_back(first[size_t(cells[i].volume)] + cells[i].tet);
  nlohmann::json out = {{"count", cells.size()}, {"ids", std::move(ids)}};
  if (cells.size() > maxIds) out["ids_truncated"] = true;
  return out;
}

}  // namespace vkvr::harness
