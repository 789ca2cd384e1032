// Triangles binned by the bounding boxes of their projections into a grid
// of screen cells, so that a pixel's ray tests only the triangles of its
// cell: the boundary faces a ray may enter a tet mesh through (ray_walk.h),
// and the triangles of opaque surfaces (surface_hits.h). Cells are about
// 2 sqrt(pixels / triangles) pixels on a side (1 to 64). Triangles that
// straddle the eye plane in perspective cannot be projected and are listed
// for every ray.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "camera/camera.h"

namespace vkvr {

class ScreenBins {
 public:
  // triangles: world corners of each triangle, in the order their indices name them.
  ScreenBins(const Camera& camera, const std::vector<std::array<glm::dvec3, 3>>& triangles);

  // Calls visit(index) for every triangle a ray through continuous image
  // position (px, py) may cross.
  template <class Visit>
  void forEach(double px, double py, Visit&& visit) const {
    if (binsX_ > 0 && binsY_ > 0) {
      const int bx = std::clamp(int(std::floor(px / binSize_)), 0, binsX_ - 1);
      const int by = std::clamp(int(std::floor(py / binSize_)), 0, binsY_ - 1);
      const size_t b = size_t(by) * size_t(binsX_) + size_t(bx);
      for (int32_t i = binStart_[b]; i < binStart_[b + 1]; ++i) visit(binItems_[size_t(i)]);
    }
    for (int32_t f : everywhere_) visit(f);
  }

 private:
  int binSize_ = 1, binsX_ = 0, binsY_ = 0;
  std::vector<int32_t> binStart_, binItems_, everywhere_;
};

}  // namespace vkvr
