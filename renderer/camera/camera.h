// The spec's camera conventions (specs/README.md, "Camera"), in one place so
// that the exact integrator, the projected-tetrahedra renderer and the harness
// agree on every pixel:
//   w = normalize(eye - look_at), u = normalize(up x w), v = w x u
//   (handedness "left" mirrors u). Pixel (i, j) with j = 0 the top row has
//   x = left + (i + 0.5)(right - left)/W, y = top - (j + 0.5)(top - bottom)/H
//   at "center" (no 0.5 at "corner"). Depth of p is dot(p - eye, -w); only
//   depths in [near, far] contribute.
#pragma once

#include <glm/glm.hpp>

#include "spec/spec.h"

namespace vkvr {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
  double tMin = 0.0;     // ray parameters bounding depth in [near, far]
  double tMax = 0.0;
};

class Camera {
 public:
  Camera(const ViewSpec& view, const ImageSpec& image);

  // Window coordinates (x, y) on the view plane of the continuous image
  // position (px, py), in pixels from the top-left corner of the picture
  // (px in [0, W], py in [0, H]); pixel (i, j)'s sample point is
  // (i + o, j + o) with o = 0.5 for "center", 0 for "corner".
  glm::dvec2 windowPoint(double px, double py) const;
  // The continuous image position of stored row/column (i, j): honours
  // image.origin (bottom_left stores the bottom row first).
  glm::dvec2 samplePosition(int i, int j) const;

  Ray rayThrough(double px, double py) const;

  // Projection of a world point: x = continuous pixel column, y = continuous
  // pixel row from the top, z = depth dot(p - eye, -w).
  glm::dvec3 project(const glm::dvec3& p) const;
  double depth(const glm::dvec3& p) const { return glm::dot(p - eye_, -w_); }

  const glm::dvec3& u() const { return u_; }
  const glm::dvec3& v() const { return v_; }
  const glm::dvec3& w() const { return w_; }
  const glm::dvec3& eye() const { return eye_; }
  const ViewSpec& view() const { return view_; }
  int width() const { return width_; }
  int height() const { return height_; }
  bool perspective() const { return view_.projection == Projection::Perspective; }
  double sampleOffset() const { return sampleOffset_; }
  bool bottomLeftOrigin() const { return bottomLeft_; }

 private:
  ViewSpec view_;
  int width_, height_;
  double sampleOffset_;
  bool bottomLeft_;
  glm::dvec3 eye_, u_, v_, w_;
};

// The background colour behind pixel (i, j) of the stored image (checkerboard
// squares are square_size pixels on a side, counted from the stored top-left).
glm::dvec3 backgroundColor(const BackgroundSpec& background, int i, int j);

}  // namespace vkvr
