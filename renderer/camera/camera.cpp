#include "camera/camera.h"

#include <cmath>

namespace vkvr {

Camera::Camera(const ViewSpec& view, const ImageSpec& image)
    : view_(view),
      width_(image.width),
      height_(image.height),
      sampleOffset_(image.sample == SamplePoint::Center ? 0.5 : 0.0),
      bottomLeft_(image.origin == ImageOrigin::BottomLeft),
      eye_(view.eye) {
  w_ = glm::normalize(view.eye - view.look_at);
  u_ = glm::normalize(glm::cross(view.up, w_));
  v_ = glm::cross(w_, u_);
  if (view.handedness == Handedness::Left) u_ = -u_;
}

glm::dvec2 Camera::windowPoint(double px, double py) const {
  return {view_.left + px * (view_.right - view_.left) / width_,
          view_.top - py * (view_.top - view_.bottom) / height_};
}

glm::dvec2 Camera::samplePosition(int i, int j) const {
  const int row = bottomLeft_ ? height_ - 1 - j : j;
  // For a bottom-left origin the sample offset is measured from the pixel's
  // lower edge, so "corner" means the lower-left corner of the pixel.
  const double py = bottomLeft_ ? row + 1.0 - sampleOffset_ : row + sampleOffset_;
  return {i + sampleOffset_, py};
}

Ray Camera::rayThrough(double px, double py) const {
  const glm::dvec2 xy = windowPoint(px, py);
  Ray r;
  if (perspective()) {
    r.origin = eye_;
    r.direction = glm::normalize(-view_.view_plane_distance * w_ + xy.x * u_ + xy.y * v_);
  } else {
    r.origin = eye_ + xy.x * u_ + xy.y * v_;
    r.direction = -w_;
  }
  // depth(origin + t d) = depth(origin) + t dot(d, -w); the origin's depth is 0.
  const double depthPerT = glm::dot(r.direction, -w_);
  r.tMin = view_.near / depthPerT;
  r.tMax = view_.far / depthPerT;
  return r;
}

glm::dvec3 Camera::project(const glm::dvec3& p) const {
  const glm::dvec3 q = p - eye_;
  const double z = glm::dot(q, -w_);
  double x = glm::dot(q, u_), y = glm::dot(q, v_);
  if (perspective()) {
    x *= view_.view_plane_distance / z;
    y *= view_.view_plane_distance / z;
  }
  const double px = (x - view_.left) / (view_.right - view_.left) * width_;
  const double py = (view_.top - y) / (view_.top - view_.bottom) * height_;
  return {px, py, z};
}

glm::dvec3 backgroundColor(const BackgroundSpec& background, int i, int j) {
  if (background.type == BackgroundType::Solid) return background.color;
  const auto s = background.square_size;
  const long a = static_cast<long>(std::floor(i / s)), b = static_cast<long>(std::floor(j / s));
  return ((a + b) % 2 == 0) ? background.color : background.color2;
}

}  // namespace vkvr
