// The feature masks, checked against geometry known in closed form: a tet
// seen straight down the z axis, the plane x + 2y = c as the iso-surface of a
// linear field, a disc's boundary, checkerboard squares.
#include "mesh_overlay.h"

#include <algorithm>
#include <tuple>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "constructed_scene.h"

namespace vkvr::harness {
namespace {

using vkvr::testing::kuhnBox;
using vkvr::testing::orthographicSpec;

cv::Mat projectedEdgeLines(const Camera& camera, const std::vector<Volume>& volumes) {
  return drawSegments(projectedEdgeSegments(camera, volumes), camera.width(), camera.height());
}
cv::Mat isoContourLines(const Camera& camera, const std::vector<Volume>& volumes, const std::vector<double>& c) {
  return drawSegments(isoContourSegments(camera, volumes, c), camera.width(), camera.height());
}
// Within radius px of a drawn line.
cv::Mat dilateLines(const cv::Mat& lines, int radius) {
  cv::Mat out;
  cv::dilate(lines, out, cv::getStructuringElement(cv::MORPH_RECT, {2 * radius + 1, 2 * radius + 1}));
  return out;
}

TEST(StoredPixel, SamplePointsMapToTheirIndicesForBothOriginsAndSamplePoints) {
  for (ImageOrigin origin : {ImageOrigin::TopLeft, ImageOrigin::BottomLeft})
    for (SamplePoint sample : {SamplePoint::Center, SamplePoint::Corner}) {
      Spec spec = orthographicSpec({0, 0, 0}, {0, 0, 1}, 1.0, 16, 8);
      spec.image.origin = origin;
      spec.image.sample = sample;
      const Camera camera(spec.view, spec.image);
      for (auto [i, j] : {std::pair{0, 0}, {3, 5}, {15, 7}}) {
        // The world point on the ray of stored pixel (i, j) (camera.h's own convention).
        const glm::dvec2 s = camera.samplePosition(i, j);
        const Ray ray = camera.rayThrough(s.x, s.y);
        const glm::dvec2 p = storedPixel(camera, camera.project(ray.origin + 3.0 * ray.direction));
        EXPECT_NEAR(p.x, i, 1e-9);
        EXPECT_NEAR(p.y, j, 1e-9);
      }
    }
}

// One tet whose projection down z is the triangle (0,0), (2,0), (0,2) plus an
// apex above (0.5, 0.5); 64 x 64 pixels, 16 px per unit, placed so that
// world (x, y) falls on stored pixel (16x + 24, 40 - 16y).
struct TopDownTet : ::testing::Test {
  Spec spec = orthographicSpec({0.5 - 1.0 / 32, 0.5 + 1.0 / 32, 0}, {0, 0, 1}, 2.0, 64, 64);
  Camera camera{spec.view, spec.image};
  std::vector<Volume> volumes{1};
  TopDownTet() {
    volumes[0].mesh.points = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, 1}};
    volumes[0].mesh.tets = {{0, 1, 2, 3}};
    volumes[0].scalar = {0, 0, 0, 1};
  }
  cv::Point pixel(double x, double y) const { return {int(std::lround(16 * x + 24)), int(std::lround(40 - 16 * y))}; }
};

TEST_F(TopDownTet, EdgesAreDrawnAndNothingElse) {
  const cv::Mat lines = projectedEdgeLines(camera, volumes);
  ASSERT_EQ(lines.size(), cv::Size(64, 64));
  const glm::dvec2 v[4] = {{0, 0}, {2, 0}, {0, 2}, {0.5, 0.5}};
  const int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& e : edges)
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
      const glm::dvec2 q = v[e[0]] + t * (v[e[1]] - v[e[0]]);
      EXPECT_TRUE(dilateLines(lines, 1).at<uint8_t>(pixel(q.x, q.y)) != 0) << q.x << "," << q.y;
    }
  // Inside the big triangle, away from every edge; and outside the triangle.
  EXPECT_EQ(dilateLines(lines, 2).at<uint8_t>(pixel(0.8, 0.8)), 0);
  EXPECT_EQ(lines.at<uint8_t>(pixel(2.0, 2.0)), 0);
  // One pixel wide: the edge y = 0 from x = 0 to 2 spans 33 pixels of one row.
  EXPECT_EQ(cv::countNonZero(lines.row(pixel(1, 0).y)), 33);
}

TEST_F(TopDownTet, BottomLeftOriginFlipsRows) {
  Spec flipped = spec;
  flipped.image.origin = ImageOrigin::BottomLeft;
  cv::Mat expected;
  cv::flip(projectedEdgeLines(camera, volumes), expected, 0);
  const cv::Mat lines = projectedEdgeLines(Camera(flipped.view, flipped.image), volumes);
  EXPECT_EQ(cv::countNonZero(lines != expected), 0);
}

TEST(ProjectedEdges, PerspectiveClipsAtTheNearPlane) {
  // An edge from behind the eye to in front of it: only the part in front is drawn,
  // so the picture is a segment ending where the edge reaches depth near.
  Spec spec = orthographicSpec({0, 0, 0}, {0, 0, 1}, 1.0, 64, 64);
  spec.view.projection = Projection::Perspective;
  spec.view.eye = {0, 0, 2};
  spec.view.near = 1.0;
  const Camera camera(spec.view, spec.image);
  std::vector<Volume> volumes(1);
  volumes[0].mesh.points = {{0.5, 0, 3}, {0.5, 0, -2}, {0.5, 0.5, -2}, {0, 0.5, -2}};
  volumes[0].mesh.tets = {{0, 1, 2, 3}};
  const cv::Mat lines = projectedEdgeLines(camera, volumes);
  // The edge 0-1 (x = 0.5, y = 0) projects onto stored row 31.5 from window
  // x = 0.5/1 (depth 1) to 0.5/4 (depth 4): columns 32(x + 1) - 0.5 = 47.5 to
  // 35.5. Unclipped, the end behind the eye would land on column 15.5.
  int first = 64, last = -1;
  for (int i = 0; i < 64; ++i)
    if (lines.at<uint8_t>(31, i) || lines.at<uint8_t>(32, i)) first = std::min(first, i), last = std::max(last, i);
  EXPECT_NEAR(first, 35.5, 1.5);
  EXPECT_NEAR(last, 47.5, 1.5);
}

TEST(TransferBreakpoints, DistinctSortedS) {
  TransferFunctionSpec tf;
  for (double s : {0.5, 0.0, 0.5, 1.0}) tf.points.push_back({s, {1, 1, 1}, 1.0});
  EXPECT_EQ(transferBreakpoints(tf), (std::vector<double>{0.0, 0.5, 1.0}));
}

TEST(IsoContours, LinearFieldGivesTheProjectedIsoPlane) {
  // s = x + 2y on [0,2]^3; seen down z, the iso-surface s = c is the plane
  // x + 2y = c, which projects onto the image line x + 2y = c.
  const Spec spec = orthographicSpec({1, 1, 1}, {0, 0, 1}, 1.25, 80, 80);  // 32 px per unit
  const Camera camera(spec.view, spec.image);
  const std::vector<Volume> volumes{kuhnBox(2, [](const glm::dvec3& p) { return p.x + 2 * p.y; })};
  const double c = 2.7;
  const cv::Mat lines = isoContourLines(camera, volumes, {-5.0, c, 50.0});
  auto world = [](int i, int j) { return glm::dvec2((i + 0.5) / 32.0 - 0.25, 2.25 - (j + 0.5) / 32.0); };
  int marked = 0;
  for (int j = 0; j < 80; ++j)
    for (int i = 0; i < 80; ++i)
      if (lines.at<uint8_t>(j, i)) {
        ++marked;
        const glm::dvec2 w = world(i, j);
        // Within a pixel of the line: distance |x + 2y - c| / sqrt(5) <= 1/32.
        EXPECT_LE(std::abs(w.x + 2 * w.y - c) / std::sqrt(5.0), 1.0 / 32) << i << "," << j;
      }
  // The line crosses the box from (0, 1.35) to (2, 0.35); drawn 8-connected,
  // its pixel count is its larger extent, 2 units = 64 px (a little more where
  // the per-face pieces round differently).
  EXPECT_GE(marked, 64);
  EXPECT_LE(marked, 80);
  // A breakpoint outside the scalar range draws nothing.
  EXPECT_EQ(cv::countNonZero(isoContourLines(camera, volumes, {-1.0, 7.0})), 0);
}

// Two tets sharing the face (1, 2, 3), tets (0, 1, 2, 3) and (4, 2, 1, 3).
Volume twoTetsSharingAFace() {
  Volume v;
  v.mesh.points = {{-1, 0, 0}, {0, -1, -0.5}, {0, 1, -0.5}, {0, 0, 1}, {1, 0, 0}};
  v.mesh.tets = {{0, 1, 2, 3}, {4, 2, 1, 3}};
  return v;
}

TEST(IsoContours, CellDataDrawsFacesBetweenCellsOnOppositeSides) {
  const Spec spec = orthographicSpec({0, 0, 0}, {0.3, 0.2, 1}, 1.5, 64, 64);
  const Camera camera(spec.view, spec.image);
  // Two tets sharing the face (1, 2, 3).
  std::vector<Volume> volumes = {twoTetsSharingAFace()};
  volumes[0].location = FieldLocation::Cell;
  volumes[0].scalar = {0.0, 1.0};
  volumes[0].topology = buildTopology(volumes[0].mesh);
  const cv::Mat lines = isoContourLines(camera, volumes, {0.5});
  // Exactly the shared triangle's edges.
  std::vector<Volume> face(1);
  face[0].mesh.points = volumes[0].mesh.points;
  face[0].mesh.tets = {{1, 2, 3, 3}};  // its edges: 1-2, 1-3, 2-3 (and a zero-length 3-3)
  EXPECT_EQ(cv::countNonZero(lines != projectedEdgeLines(camera, face)), 0);
  EXPECT_GT(cv::countNonZero(lines), 0);
  EXPECT_EQ(cv::countNonZero(isoContourLines(camera, volumes, {2.0})), 0);
}

TEST(BreakpointCellEdges, TheEdgesOfTheTetsWhoseCornerScalarsHoldABreakpoint) {
  const Spec spec = orthographicSpec({0, 0, 0}, {0.3, 0.2, 1}, 1.5, 64, 64);
  const Camera camera(spec.view, spec.image);
  // Two tets sharing the face (1, 2, 3): scalars [0, 1] and [1, 2].
  std::vector<Volume> volumes = {twoTetsSharingAFace()};
  volumes[0].scalar = {0.0, 1.0, 1.0, 1.0, 2.0};
  const auto edgesOf = [&](std::vector<std::array<int32_t, 4>> tets) {
    std::vector<Volume> v = volumes;
    v[0].mesh.tets = std::move(tets);
    return projectedEdgeSegments(camera, v);
  };
  const auto same = [](const ImageSegments& x, const ImageSegments& y) {
    if (x.size() != y.size()) return false;
    for (size_t k = 0; k < x.size(); ++k)
      if (x[k].a != y[k].a || x[k].b != y[k].b) return false;
    return true;
  };
  // 0.5 lies in the first tet only: its six edges, each once.
  EXPECT_EQ(breakpointCellEdgeSegments(camera, volumes, {0.5}).size(), 6u);
  EXPECT_TRUE(same(breakpointCellEdgeSegments(camera, volumes, {0.5}), edgesOf({volumes[0].mesh.tets[0]})));
  EXPECT_TRUE(same(breakpointCellEdgeSegments(camera, volumes, {1.5, 9.0}), edgesOf({volumes[0].mesh.tets[1]})));
  // A corner exactly at the breakpoint counts as above (isoPolygon's rule):
  // 1 is in the first tet ([0, 1] has corners below and at it), not the
  // second (all at or above); 0 and 2 in neither but the second for 2.
  EXPECT_TRUE(same(breakpointCellEdgeSegments(camera, volumes, {1.0}), edgesOf({volumes[0].mesh.tets[0]})));
  EXPECT_TRUE(breakpointCellEdgeSegments(camera, volumes, {0.0, -1.0, 3.0}).empty());
  // Both: the shared face's edges once (9 edges in all).
  EXPECT_EQ(breakpointCellEdgeSegments(camera, volumes, {0.5, 1.5}).size(), 9u);
  // Cell data: a cell holds one value.
  volumes[0].location = FieldLocation::Cell;
  volumes[0].scalar = {0.0, 2.0};
  EXPECT_TRUE(breakpointCellEdgeSegments(camera, volumes, {0.5, 1.0}).empty());
}

TEST(VaryingCellEdges, TheMostVaryingTetsEdgesFirstWithinTheSampleBudget) {
  const Spec spec = orthographicSpec({0, 0, 0}, {0.3, 0.2, 1}, 1.5, 64, 64);
  const Camera camera(spec.view, spec.image);
  // Two tets sharing the face (1, 2, 3), both with a longest edge of 2 (1-2):
  // scalars [0, 1] and [1, 3]. Red emission and extinction both s (the table
  // linear from s = 0 to 4), so the variation over [lo, hi] is 2 (hi - lo):
  // 2 for the first tet, 4 for the second, which comes first.
  std::vector<Volume> volumes = {twoTetsSharingAFace()};
  volumes[0].scalar = {0.0, 1.0, 1.0, 1.0, 3.0};
  TransferFunctionSpec tf;
  tf.points = {{0.0, {1, 0, 0}, 0.0}, {4.0, {1, 0, 0}, 4.0}};
  const auto sorted = [](ImageSegments x) {
    std::sort(x.begin(), x.end(), [](const ImageSegment& p, const ImageSegment& q) {
      return std::tie(p.a.x, p.a.y, p.b.x, p.b.y) < std::tie(q.a.x, q.a.y, q.b.x, q.b.y);
    });
    return x;
  };
  const auto edgesOf = [&](std::vector<std::array<int32_t, 4>> tets) {
    std::vector<Volume> v = volumes;
    v[0].mesh.tets = std::move(tets);
    return sorted(projectedEdgeSegments(camera, v));
  };
  const auto same = [](const ImageSegments& x, const ImageSegments& y) {
    if (x.size() != y.size()) return false;
    for (size_t k = 0; k < x.size(); ++k)
      if (x[k].a != y[k].a || x[k].b != y[k].b) return false;
    return true;
  };
  const auto samplesOf = [](const ImageSegments& x) {
    int64_t n = 0;
    for (const ImageSegment& s : x) n += int64_t(glm::length(s.b - s.a));
    return n;
  };
  const ImageSegments second = edgesOf({volumes[0].mesh.tets[1]}), both = edgesOf(volumes[0].mesh.tets);
  // All: the second tet's six edges, then the first's three not shared.
  const ImageSegments all = varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 3.0);
  ASSERT_EQ(all.size(), 9u);
  EXPECT_TRUE(same(sorted(ImageSegments(all.begin(), all.begin() + 6)), second));
  EXPECT_TRUE(same(sorted(all), both));
  // A budget of the second tet's sample points takes its edges alone; one
  // fewer stops before its sixth edge (each is about 20 px long), the first
  // five as taken with the whole budget.
  EXPECT_TRUE(same(sorted(varyingCellEdgeSegments(camera, volumes, tf, samplesOf(second), 3.0)), second));
  EXPECT_TRUE(same(varyingCellEdgeSegments(camera, volumes, tf, samplesOf(second) - 1, 3.0),
                   ImageSegments(all.begin(), all.begin() + 5)));
  // The first tet varies more once its range is the wider ([0, 1] against
  // [1, 1.5]): its edges come first.
  volumes[0].scalar = {0.0, 1.0, 1.0, 1.0, 1.5};
  const ImageSegments firstFirst = varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 3.0);
  ASSERT_EQ(firstFirst.size(), 9u);
  EXPECT_TRUE(same(sorted(ImageSegments(firstFirst.begin(), firstFirst.begin() + 6)), edgesOf({volumes[0].mesh.tets[0]})));
  // Narrower in projection than asked (the tets are about 20 px wide here):
  // none. Nor where the table is constant over the scalars, nor for cell data.
  EXPECT_TRUE(varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 200.0).empty());
  TransferFunctionSpec flat;
  flat.points = {{5.0, {1, 0, 0}, 1.0}, {6.0, {0, 1, 0}, 2.0}};
  EXPECT_TRUE(varyingCellEdgeSegments(camera, volumes, flat, 1 << 20, 3.0).empty());
  volumes[0].location = FieldLocation::Cell;
  volumes[0].scalar = {0.0, 2.0};
  EXPECT_TRUE(varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 3.0).empty());
}

TEST(VaryingCellEdges, WidthIsAcrossEveryDirectionNotFromTheDiagonals) {
  // A tet seen down z as a 4 x 4 px square (32 px per unit, corners
  // alternately at z 0 and 0.5): its width is 4 across the sides, its
  // diagonals 5.7 long with the other two corners 2.8 px either side. Kept at
  // 3 px and at 3.9, not at 4.1.
  const Spec spec = orthographicSpec({0, 0, 0}, {0, 0, 1}, 1.0, 64, 64);
  const Camera camera(spec.view, spec.image);
  const double side = 4.0 / 32.0;
  Volume v;
  v.mesh.points = {{0, 0, 0}, {side, 0, 0.5}, {side, side, 0}, {0, side, 0.5}};
  v.mesh.tets = {{0, 1, 2, 3}};
  v.scalar = {0.0, 1.0, 2.0, 3.0};
  TransferFunctionSpec tf;
  tf.points = {{0.0, {1, 0, 0}, 0.0}, {4.0, {1, 0, 0}, 4.0}};
  const std::vector<Volume> volumes = {v};
  EXPECT_EQ(varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 3.0).size(), 6u);
  EXPECT_EQ(varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 3.9).size(), 6u);
  EXPECT_TRUE(varyingCellEdgeSegments(camera, volumes, tf, 1 << 20, 4.1).empty());
}

TEST(Silhouette, BoundaryOfADiscNotTheImageBorder) {
  cv::Mat mask = cv::Mat::zeros(64, 64, CV_8U);
  cv::circle(mask, {32, 32}, 20, 255, cv::FILLED);
  const cv::Mat s = silhouetteLines(mask);
  EXPECT_EQ(s.at<uint8_t>(32, 12), 255);  // leftmost pixel of the disc
  EXPECT_EQ(s.at<uint8_t>(32, 32), 0);    // centre
  EXPECT_EQ(s.at<uint8_t>(32, 11), 0);    // just outside
  // Every marked pixel is a disc pixel with an outside 4-neighbour.
  for (int j = 1; j < 63; ++j)
    for (int i = 1; i < 63; ++i) {
      const bool boundary = mask.at<uint8_t>(j, i) &&
                            (!mask.at<uint8_t>(j - 1, i) || !mask.at<uint8_t>(j + 1, i) ||
                             !mask.at<uint8_t>(j, i - 1) || !mask.at<uint8_t>(j, i + 1));
      EXPECT_EQ(s.at<uint8_t>(j, i) != 0, boundary);
    }
  EXPECT_EQ(cv::countNonZero(silhouetteLines(cv::Mat(16, 16, CV_8U, cv::Scalar(255)))), 0);
}

TEST(Checkerboard, LinesExactlyWhereTheBackgroundColourChanges) {
  BackgroundSpec bg;
  bg.type = BackgroundType::Checkerboard;
  bg.square_size = 4;
  const ImageSegments lines = checkerboardEdgeSegments(bg, 12, 10);
  const auto has = [&](int axis, double at) {
    return std::any_of(lines.begin(), lines.end(), [&](const ImageSegment& s) { return s.a[axis] == at && s.b[axis] == at; });
  };
  // backgroundColor changes between pixel i - 1 and i exactly where a line runs at i - 1/2.
  for (int i = 1; i < 12; ++i) EXPECT_EQ(has(0, i - 0.5), backgroundColor(bg, i, 0) != backgroundColor(bg, i - 1, 0)) << i;
  for (int j = 1; j < 10; ++j) EXPECT_EQ(has(1, j - 0.5), backgroundColor(bg, 0, j) != backgroundColor(bg, 0, j - 1)) << j;
  EXPECT_EQ(lines.size(), 2u + 2u);  // columns 4, 8; rows 4, 8
  for (const ImageSegment& s : lines) EXPECT_EQ(glm::length(s.b - s.a), s.a.x == s.b.x ? 10.0 : 12.0);
  bg.type = BackgroundType::Solid;
  EXPECT_TRUE(checkerboardEdgeSegments(bg, 12, 10).empty());
}

TEST(Overlay, SignedDifferenceInGreyWithTheClassGeometryInColour) {
  cv::Mat sd = cv::Mat::zeros(8, 8, CV_32F);
  for (int i = 0; i < 8; ++i) sd.at<float>(0, i) = 1.0f, sd.at<float>(1, i) = -1.0f;  // the 99th percentile of |SD| is 1
  cv::Mat faint = cv::Mat::zeros(8, 8, CV_8U), strong = faint.clone();
  faint.at<uint8_t>(5, 5) = 255;
  strong.at<uint8_t>(6, 6) = 255;
  const cv::Vec3b colour(0, 200, 100);
  const cv::Mat p = overlayPicture(sd, faint, strong, colour);
  ASSERT_EQ(p.type(), CV_8UC3);
  EXPECT_EQ(p.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));  // SD at +scale: white
  EXPECT_EQ(p.at<cv::Vec3b>(1, 0), cv::Vec3b(0, 0, 0));        // at -scale: black
  EXPECT_EQ(p.at<cv::Vec3b>(4, 4), cv::Vec3b(128, 128, 128));  // 0: mid-grey
  EXPECT_EQ(p.at<cv::Vec3b>(6, 6), colour);
  EXPECT_EQ(p.at<cv::Vec3b>(5, 5), cv::Vec3b(96, 146, 121));    // a quarter of the colour over the grey
}

}  // namespace
}  // namespace vkvr::harness
