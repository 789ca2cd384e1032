#include "camera/camera.h"

#include <gtest/gtest.h>

namespace vkvr {
namespace {

ViewSpec orthoView() {
  ViewSpec v;
  v.eye = {0, 0, 5};
  v.look_at = {0, 0, 0};
  v.up = {0, 1, 0};
  v.left = -2;
  v.right = 2;
  v.bottom = -1;
  v.top = 1;
  v.near = 1;
  v.far = 9;
  return v;
}

ImageSpec image(int w, int h, SamplePoint s = SamplePoint::Center) {
  ImageSpec i;
  i.width = w;
  i.height = h;
  i.sample = s;
  return i;
}

TEST(Camera, BasisIsRightHandedAndFollowsTheSpec) {
  Camera c(orthoView(), image(4, 2));
  EXPECT_EQ(c.w(), glm::dvec3(0, 0, 1));
  EXPECT_EQ(c.u(), glm::dvec3(1, 0, 0));
  EXPECT_EQ(c.v(), glm::dvec3(0, 1, 0));
  ViewSpec left = orthoView();
  left.handedness = Handedness::Left;
  EXPECT_EQ(Camera(left, image(4, 2)).u(), glm::dvec3(-1, 0, 0));
}

TEST(Camera, PixelCentersAndCornersFollowTheSpecFormula) {
  Camera c(orthoView(), image(4, 2));
  // x = left + (i + 0.5)(right - left)/W, y = top - (j + 0.5)(top - bottom)/H
  glm::dvec2 p = c.samplePosition(0, 0);
  glm::dvec2 xy = c.windowPoint(p.x, p.y);
  EXPECT_DOUBLE_EQ(xy.x, -2 + 0.5 * 4.0 / 4);
  EXPECT_DOUBLE_EQ(xy.y, 1 - 0.5 * 2.0 / 2);
  Camera k(orthoView(), image(4, 2, SamplePoint::Corner));
  p = k.samplePosition(3, 1);
  xy = k.windowPoint(p.x, p.y);
  EXPECT_DOUBLE_EQ(xy.x, -2 + 3 * 1.0);
  EXPECT_DOUBLE_EQ(xy.y, 1 - 1 * 1.0);
}

TEST(Camera, BottomLeftOriginStoresTheBottomRowFirst) {
  ImageSpec im = image(4, 2);
  im.origin = ImageOrigin::BottomLeft;
  Camera c(orthoView(), im);
  glm::dvec2 p = c.samplePosition(0, 0);
  EXPECT_DOUBLE_EQ(c.windowPoint(p.x, p.y).y, -0.5);
}

TEST(Camera, OrthographicRaysClipToNearAndFar) {
  Camera c(orthoView(), image(4, 2));
  Ray r = c.rayThrough(2, 1);
  EXPECT_EQ(r.origin, glm::dvec3(0, 0, 5));
  EXPECT_EQ(r.direction, glm::dvec3(0, 0, -1));
  EXPECT_DOUBLE_EQ(r.tMin, 1);
  EXPECT_DOUBLE_EQ(r.tMax, 9);
}

TEST(Camera, PerspectiveRaysPassThroughTheViewPlanePoint) {
  ViewSpec v = orthoView();
  v.projection = Projection::Perspective;
  v.view_plane_distance = 2;
  Camera c(v, image(4, 2));
  Ray r = c.rayThrough(4, 0);  // window corner (2, 1)
  const glm::dvec3 expected = glm::normalize(glm::dvec3(2, 1, -2));
  EXPECT_NEAR(glm::length(r.direction - expected), 0, 1e-15);
  // depth = t * dot(d, -w) must equal near at tMin
  EXPECT_NEAR(r.tMin * glm::dot(r.direction, glm::dvec3(0, 0, -1)), 1, 1e-14);
  // project() inverts rayThrough()
  const glm::dvec3 q = c.project(r.origin + 3.0 * r.direction);
  EXPECT_NEAR(q.x, 4, 1e-12);
  EXPECT_NEAR(q.y, 0, 1e-12);
}

TEST(Camera, CheckerboardAlternatesBySquare) {
  BackgroundSpec b;
  b.type = BackgroundType::Checkerboard;
  b.color = {0, 0, 0};
  b.color2 = {1, 1, 1};
  b.square_size = 4;
  EXPECT_EQ(backgroundColor(b, 0, 0), b.color);
  EXPECT_EQ(backgroundColor(b, 3, 3), b.color);
  EXPECT_EQ(backgroundColor(b, 4, 0), b.color2);
  EXPECT_EQ(backgroundColor(b, 4, 4), b.color);
}

}  // namespace
}  // namespace vkvr
