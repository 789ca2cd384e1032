#include "exact/screen_bins.h"

#include <algorithm>
#include <cmath>

namespace vkvr {

ScreenBins::ScreenBins(const Camera& camera, const std::vector<std::array<glm::dvec3, 3>>& triangles) {
  const int w = camera.width(), h = camera.height();
  const double perBin = double(w) * h / std::max<size_t>(triangles.size(), 1);
  binSize_ = std::clamp(int(std::lround(2 * std::sqrt(perBin))), 1, 64);
  binsX_ = (w + binSize_ - 1) / binSize_;
  binsY_ = (h + binSize_ - 1) / binSize_;

  // Two passes (count, fill) into a compressed bin -> triangles table.
  struct Box {
    int x0, x1, y0, y1;
  };
  std::vector<Box> boxes(triangles.size(), Box{0, -1, 0, -1});
  for (size_t f = 0; f < triangles.size(); ++f) {
    glm::dvec3 p[3];
    for (int i = 0; i < 3; ++i) p[i] = camera.project(triangles[f][size_t(i)]);
    if (camera.perspective()) {
      const double zs = std::max({std::fabs(p[0].z), std::fabs(p[1].z), std::fabs(p[2].z)}) * 1e-9;
      const bool front = p[0].z > zs && p[1].z > zs && p[2].z > zs;
      const bool behind = p[0].z < -zs && p[1].z < -zs && p[2].z < -zs;
      if (!front && !behind) {
        everywhere_.push_back(int32_t(f));
        continue;
      }
    }
    const double x0 = std::min({p[0].x, p[1].x, p[2].x}), x1 = std::max({p[0].x, p[1].x, p[2].x});
    const double y0 = std::min({p[0].y, p[1].y, p[2].y}), y1 = std::max({p[0].y, p[1].y, p[2].y});
    // A margin far above the rounding of project() against rayThrough().
    const double mx = 1e-6 * (1 + std::max(std::fabs(x0), std::fabs(x1)));
    const double my = 1e-6 * (1 + std::max(std::fabs(y0), std::fabs(y1)));
    if (x1 < -mx || y1 < -my || x0 > w + mx || y0 > h + my) continue;
    auto bin = [&](double v, int n) { return std::clamp(int(std::floor(v / binSize_)), 0, n - 1); };
    boxes[f] = {bin(x0 - mx, binsX_), bin(x1 + mx, binsX_), bin(y0 - my, binsY_), bin(y1 + my, binsY_)};
  }
  binStart_.assign(size_t(binsX_) * size_t(binsY_) + 1, 0);
  for (const Box& b : boxes)
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x) ++binStart_[size_t(y) * size_t(binsX_) + size_t(x) + 1];
  for (size_t i = 1; i < binStart_.size(); ++i) binStart_[i] += binStart_[i - 1];
  binItems_.resize(size_t(binStart_.back()));
  std::vector<int32_t> fill(binStart_.begin(), binStart_.end() - 1);
  for (size_t f = 0; f < boxes.size(); ++f)
    for (int y = boxes[f].y0; y <= boxes[f].y1; ++y)
      for (int x = boxes[f].x0; x <= boxes[f].x1; ++x)
        binItems_[size_t(fill[size_t(y) * size_t(binsX_) + size_t(x)]++)] = int32_t(f);
}

}  // namespace vkvr
