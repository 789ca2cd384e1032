// Alignment classification on constructed structured-difference images whose
// alignment is known by construction: kinks and steps along projected mesh
// edges (grid), at any density of edges; rows and columns, and oscillations
// with the depth of the volume's boundary (view); a band on a breakpoint
// iso-contour (tf); a rim along the silhouette and checkerboard square edges
// (background); round blobs, smooth fields and noise (no class); several at
// once. The pictures are drawn here from the camera and closed-form geometry,
// independently of the geometry under test; every image carries a weak noise
// floor, as a real difference does.
#include "alignment.h"

#include <cmath>
#include <iostream>
#include <optional>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "constructed_scene.h"

namespace vkvr::harness {
namespace {

using vkvr::testing::kuhnBox;
using vkvr::testing::orthographicSpec;

constexpr int kSize = 640;
// The constructed cases' benchmark signal: RMS(B) over the volume, against
// which the none floor is relative.
constexpr double kBenchmarkRms = 0.3;

// The convex hull of the projected corners of the box [0, side]^3 (pixel
// centres, top-left origin): the volume's footprint, and that hull's corners.
std::vector<cv::Point> footprintHull(const Camera& camera, double side) {
  std::vector<cv::Point> corners, hull;
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 q = camera.project(side * glm::dvec3(c & 1, (c >> 1) & 1, (c >> 2) & 1));
    corners.emplace_back(int(std::lround(q.x - 0.5)), int(std::lround(q.y - 0.5)));
  }
  cv::convexHull(corners, hull);
  return hull;
}

cv::Mat footprint(const Camera& camera, double side) {
  cv::Mat m = cv::Mat::zeros(camera.height(), camera.width(), CV_8U);
  cv::fillConvexPoly(m, footprintHull(camera, side), 255);
  return m;
}

void print(const char* what, const Alignment& a) {
  std::cout << "  " << what << ": label " << toString(a.label) << "  grid z " << a.grid.z << " share " << a.grid.share
            << " | tf z " << a.tf.z << " share " << a.tf.share << " | view z " << a.view.z << " share " << a.view.share
            << " (rows/columns " << a.rowsColumns.z << ", depth " << a.depthShells.z << " " << a.depthShells.field
            << ") | background z " << a.background.z << " share " << a.background.share << " (rim " << a.rim.z << ")\n";
}

bool present(const Alignment& a, AlignmentLabel label) {
  return std::any_of(a.classes.begin(), a.classes.end(), [&](const ClassEvidence& c) { return c.label == label; });
}

// A box of c^3 unit cubes (6 Kuhn tets each), seen obliquely in n x n pixels,
// with its footprint and geometry; s = x + 2y unless given.
struct Scene {
  Spec spec;
  std::vector<Volume> volumes;
  cv::Mat nonBackground;
  AlignmentGeometry geometry;
  Camera camera() const { return Camera(spec.view, spec.image); }

  Scene(int cubes, int n, const std::function<double(const glm::dvec3&)>& s = [](const glm::dvec3& p) { return p.x + 2 * p.y; }) {
    spec = orthographicSpec(glm::dvec3(0.5 * cubes), {0.9, 0.55, 1.7}, double(cubes), n, n, {0.2, 1, 0});
    spec.transfer_function.points = {{-1e3, {0, 0, 0}, 0.0}, {1e3, {1, 1, 1}, 1.0}};  // no contour inside
    volumes = {kuhnBox(cubes, s)};
    nonBackground = footprint(camera(), double(cubes));
    geometry = alignmentGeometry(spec, volumes, nonBackground);
  }
  void remake() { geometry = alignmentGeometry(spec, volumes, nonBackground); }
  // Stored pixel of a world point (pixel centres, top-left origin).
  cv::Point2d pixel(const glm::dvec3& p) const {
    const glm::dvec3 q = camera().project(p);
    return {q.x - 0.5, q.y - 0.5};
  }
  // The weak floor a real difference has: i.i.d. noise of sigma 2e-3 on the
  // footprint (deterministic).
  cv::Mat floorImage(unsigned seed = 1) const {
    cv::Mat sd = cv::Mat::zeros(spec.image.height, spec.image.width, CV_32F);
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.0f, 2e-3f);
    for (int j = 0; j < sd.rows; ++j)
      for (int i = 0; i < sd.cols; ++i)
        if (nonBackground.at<uint8_t>(j, i)) sd.at<float>(j, i) = noise(rng);
    return sd;
  }
  Alignment classify(const cv::Mat& sd, const char* what) const {
    cv::Mat masked = cv::Mat::zeros(sd.size(), CV_32F);
    sd.copyTo(masked, nonBackground);
    const Alignment a = classifyAlignment({masked}, geometry, {kBenchmarkRms})[0];
    print(what, a);
    return a;
  }
  std::vector<Alignment> blobs(const cv::Mat& sd, float threshold, int& count) const {
    cv::Mat labels, stats, centroids;
    count = cv::connectedComponentsWithStats((cv::abs(sd) >= threshold) & nonBackground, labels, stats, centroids, 8,
                                             CV_32S) - 1;
    return classifyBlobs(sd, labels, count, geometry);
  }
};

// The interior edges of a Kuhn box (those not on its surface, which is
// silhouette too), every k-th of the tets' edge lists: world end points.
std::vector<std::pair<glm::dvec3, glm::dvec3>> interiorEdges(const Volume& v, double side, int every) {
  std::vector<std::pair<glm::dvec3, glm::dvec3>> out;
  auto onSurface = [side](const glm::dvec3& u, const glm::dvec3& w) {
    for (int axis = 0; axis < 3; ++axis)
      for (double s : {0.0, side})
        if (u[axis] == s && w[axis] == s) return true;
    return false;
  };
  int e = 0;
  for (const auto& tet : v.mesh.tets)
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const glm::dvec3 &p = v.mesh.points[tet[a]], &q = v.mesh.points[tet[b]];
        if (!onSurface(p, q) && ++e % every == 0) out.emplace_back(p, q);
      }
  return out;
}

TEST(Alignment, ThinLinesOnInteriorEdgesAreGridAligned) {
  const Scene s(2, kSize);
  cv::Mat sd = s.floorImage();
  int drawn = 0;
  for (const auto& [p, q] : interiorEdges(s.volumes[0], 2.0, 5)) {
    const cv::Point2d u = s.pixel(p), v = s.pixel(q);
    cv::line(sd, cv::Point(int(std::lround(u.x * 16)), int(std::lround(u.y * 16))),
             cv::Point(int(std::lround(v.x * 16)), int(std::lround(v.y * 16))), 0.05, 1, cv::LINE_AA, 4);
    ++drawn;
  }
  ASSERT_GT(drawn, 20);
  const Alignment a = s.classify(sd, "lines on interior edges");
  EXPECT_GE(a.grid.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(a, AlignmentLabel::Grid));
  EXPECT_FALSE(present(a, AlignmentLabel::View));
  EXPECT_FALSE(present(a, AlignmentLabel::Tf));
  EXPECT_EQ(a.label, AlignmentLabel::Grid);
  // As blobs, each line piece is grid-aligned on its own.
  // As a blob (the lines meet at vertices: one), grid-aligned on its own.
  int count = 0;
  const auto labels = s.blobs(sd, 0.02f, count);
  ASSERT_GE(count, 1);
  EXPECT_EQ(labels[0].label, AlignmentLabel::Grid);
}

TEST(Alignment, OppositeKinksInTwoColoursAreFoundOnTheCombinedChannel) {
  // Lines on the interior edges, +0.05 in R and -0.05 in G (a hue shift, as
  // tf=pre and integration=average make): they cancel in the combined
  // channel, the mean of R, G and B. The combined channel's own grid test
  // cannot see them; pooled with the colour channels' (corrected for the
  // four), grid is present, taken from R or G.
  const Scene s(2, 320);
  cv::Mat lines = cv::Mat::zeros(320, 320, CV_32F);
  for (const auto& [p, q] : interiorEdges(s.volumes[0], 2.0, 5)) {
    const cv::Point2d u = s.pixel(p), v = s.pixel(q);
    cv::line(lines, cv::Point(int(std::lround(u.x * 16)), int(std::lround(u.y * 16))),
             cv::Point(int(std::lround(v.x * 16)), int(std::lround(v.y * 16))), 0.05, 1, cv::LINE_AA, 4);
  }
  std::vector<cv::Mat> sd = {s.floorImage(1) + lines, s.floorImage(2) - lines, s.floorImage(3)};
  sd.push_back((sd[0] + sd[1] + sd[2]) / 3.0);
  for (cv::Mat& m : sd) {
    cv::Mat masked = cv::Mat::zeros(m.size(), CV_32F);
    m.copyTo(masked, s.nonBackground);
    m = masked;
  }
  std::vector<Alignment> a = classifyAlignment(sd, s.geometry, std::vector<double>(4, kBenchmarkRms));
  print("R", a[0]);
  print("combined, own", a[3]);
  EXPECT_TRUE(present(a[0], AlignmentLabel::Grid));
  EXPECT_TRUE(present(a[1], AlignmentLabel::Grid));
  EXPECT_LT(a[3].grid.z, AlignmentOptions().zThreshold);
  const double best = std::max(a[0].grid.z, a[1].grid.z);
  poolColourChannels(a[3], {&a[0], &a[1], &a[2]});
  print("combined, pooled", a[3]);
  EXPECT_TRUE(present(a[3], AlignmentLabel::Grid));
  EXPECT_EQ(a[3].label, AlignmentLabel::Grid);
  EXPECT_TRUE(a[3].gridChannel == 0 || a[3].gridChannel == 1);
  EXPECT_LT(a[3].grid.z, best);  // corrected for the four channels
  EXPECT_EQ(toJson(a[3]).at("evidence").at("grid").at("channel_deciding"), a[3].gridChannel == 0 ? "R" : "G");
}

TEST(Alignment, StepsAndKinksAcrossTheFrontFacesEdgesAreGridAlignedAtAnyDensity) {
  // 8^3 cubes (3072 tets) in 320 x 320 pixels: projected edges within a few
  // pixels of each other everywhere. SD piecewise linear over the front
  // boundary triangles (random values at their vertices: kinks on their
  // edges), or piecewise constant (steps), against the same density with SD
  // smooth: only the first two follow the mesh.
  const Scene s(8, 320);
  const Camera camera = s.camera();
  const TetTopology topology = buildTopology(s.volumes[0].mesh);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-0.05f, 0.05f);
  std::vector<float> at(s.volumes[0].mesh.points.size());
  for (float& v : at) v = value(rng);
  cv::Mat linear = s.floorImage(), constant = s.floorImage();
  cv::Mat depth(linear.size(), CV_32F, cv::Scalar(HUGE_VALF));
  for (const auto& f : topology.boundary) {
    const auto v = tetFace(s.volumes[0].mesh.tets[size_t(f.tet)], f.face);
    const glm::dvec3 a = s.volumes[0].mesh.points[v[0]], b = s.volumes[0].mesh.points[v[1]], c = s.volumes[0].mesh.points[v[2]];
    const cv::Point2d pa = s.pixel(a), pb = s.pixel(b), pc = s.pixel(c);
    const double area = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    if (std::abs(area) < 1e-9) continue;
    const float faceValue = value(rng);
    for (int j = 0; j < linear.rows; ++j)
      for (int i = 0; i < linear.cols; ++i) {
        const double l1 = ((pb.x - i) * (pc.y - j) - (pb.y - j) * (pc.x - i)) / area;
        const double l2 = ((pc.x - i) * (pa.y - j) - (pc.y - j) * (pa.x - i)) / area;
        const double l3 = 1.0 - l1 - l2;
        if (l1 < 0 || l2 < 0 || l3 < 0) continue;
        const float d = float(l1 * camera.depth(a) + l2 * camera.depth(b) + l3 * camera.depth(c));
        if (d >= depth.at<float>(j, i)) continue;  // the front face
        depth.at<float>(j, i) = d;
        linear.at<float>(j, i) += float(l1 * at[v[0]] + l2 * at[v[1]] + l3 * at[v[2]]);
        constant.at<float>(j, i) += faceValue;
      }
  }
  cv::Mat smooth = s.floorImage();
  for (int j = 0; j < smooth.rows; ++j)
    for (int i = 0; i < smooth.cols; ++i)
      smooth.at<float>(j, i) += float(0.05 * std::sin(i / 23.0) * std::cos(j / 31.0 + 1.0));
  const Alignment kinks = s.classify(linear, "piecewise linear over the front faces");
  const Alignment steps = s.classify(constant, "piecewise constant over the front faces");
  const Alignment none = s.classify(smooth, "smooth over the same mesh");
  EXPECT_TRUE(present(kinks, AlignmentLabel::Grid));
  EXPECT_GE(kinks.gridLines.kink.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(steps, AlignmentLabel::Grid));
  EXPECT_GE(std::max(steps.gridLines.step.z, steps.gridLines.step.sparseZ), AlignmentOptions().zThreshold);
  EXPECT_LT(none.grid.z, 3.0);
  EXPECT_TRUE(none.classes.empty());
}

TEST(Alignment, RowsAndColumnsAreViewAligned) {
  const Scene s(2, kSize);
  cv::Mat sd = s.floorImage();
  for (int row : {120, 190, 250}) sd.row(row) += 0.02;
  for (int col : {150, 230}) sd.col(col) += 0.02;
  const Alignment a = s.classify(sd, "3 rows + 2 columns");
  EXPECT_GE(a.rowsColumns.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(a, AlignmentLabel::View));
  EXPECT_FALSE(present(a, AlignmentLabel::Grid));
  EXPECT_EQ(a.label, AlignmentLabel::View);
  for (int row : {120, 190, 250}) EXPECT_TRUE(std::count(a.rowsColumns.rows.begin(), a.rowsColumns.rows.end(), row)) << row;
  for (int col : {150, 230})
    EXPECT_TRUE(std::count(a.rowsColumns.columns.begin(), a.rowsColumns.columns.end(), col)) << col;
  // Lines 2 degrees off the axes are no rows: they stand out as much turned.
  cv::Mat tilted = s.floorImage();
  for (int row : {120, 190, 250})
    cv::line(tilted, {0, row}, {kSize - 1, row + int(std::lround((kSize - 1) * std::tan(2.0 * M_PI / 180)))}, 0.02, 1);
  EXPECT_LT(s.classify(tilted, "3 lines at 2 degrees").rowsColumns.z, AlignmentOptions().zThreshold);
  // Every 16th row a little brighter: tile boundaries.
  cv::Mat tiles = s.floorImage();
  for (int row = 8; row < kSize; row += 16) tiles.row(row) += 0.004;
  const Alignment t = s.classify(tiles, "every 16th row");
  EXPECT_TRUE(present(t, AlignmentLabel::View));
  // One row alone, as a blob.
  cv::Mat one = s.floorImage();
  one.row(200) += 0.05;
  one.setTo(0, ~s.nonBackground);
  int count = 0;
  const auto labels = s.blobs(one, 0.03f, count);
  ASSERT_EQ(count, 1);
  EXPECT_EQ(labels[0].label, AlignmentLabel::View);
}

// The stage classifies the blobs of all its label images as one task list
// (largest boxes first): each image's blobs must come out as that image
// classified alone, whatever the others hold (other blobs, or none).
TEST(Alignment, SeveralLabelImagesClassifyAsEachAlone) {
  const Scene s(2, kSize);
  cv::Mat lines = s.floorImage(3);
  for (const auto& [p, q] : interiorEdges(s.volumes[0], 2.0, 7)) {
    const cv::Point2d u = s.pixel(p), v = s.pixel(q);
    cv::line(lines, cv::Point(int(std::lround(u.x * 16)), int(std::lround(u.y * 16))),
             cv::Point(int(std::lround(v.x * 16)), int(std::lround(v.y * 16))), 0.05, 1, cv::LINE_AA, 4);
  }
  cv::Mat rows = s.floorImage();  // RowsAndColumnsAreViewAligned's one row
  rows.row(200) += 0.05;
  rows.setTo(0, ~s.nonBackground);
  std::vector<LabelledBlobs> images;
  for (const cv::Mat& sd : {lines, rows, s.floorImage(5)}) {
    cv::Mat labels, stats, centroids;
    const int count = cv::connectedComponentsWithStats((cv::abs(sd) >= 0.03f) & s.nonBackground, labels, stats,
                                                       centroids, 8, CV_32S) - 1;
    images.push_back({sd, labels, count});
  }
  ASSERT_GE(images[0].blobCount, 1);
  ASSERT_EQ(images[1].blobCount, 1);
  ASSERT_EQ(images[2].blobCount, 0);  // noise of sigma 2e-3 never reaches 0.03
  const std::vector<std::vector<Alignment>> together = classifyBlobs(images, s.geometry);
  ASSERT_EQ(together.size(), images.size());
  for (size_t i = 0; i < images.size(); ++i) {
    const std::vector<Alignment> alone = classifyBlobs(images[i].sd, images[i].labels, images[i].blobCount, s.geometry);
    ASSERT_EQ(together[i].size(), alone.size()) << i;
    for (size_t b = 0; b < alone.size(); ++b) EXPECT_EQ(toJson(together[i][b]), toJson(alone[b])) << i << " " << b;
  }
  EXPECT_EQ(together[1][0].label, AlignmentLabel::View);
}

TEST(Alignment, OscillationWithTheBoundarysDepthIsViewAligned) {
  // Wood grain: SD = a sin(2 pi depth / step) with the depth of the point
  // where each pixel's ray enters the box, as a ray marcher's fixed steps from
  // the eye plane leave it; in perspective, with the distance from the eye
  // (shells around it). Found with its step; a pattern in a depth the rays
  // do not have (the exit) at a step whose period is under 6 px is not.
  // Where a ray enters the box [0, 2]^3 (slab test), if it meets it.
  const auto boxEntry = [](const Ray& r) -> std::optional<double> {
    double t0 = 0, t1 = 1e9;
    for (int axis = 0; axis < 3; ++axis) {
      const double a = (0 - r.origin[axis]) / r.direction[axis], b = (2 - r.origin[axis]) / r.direction[axis];
      t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
    }
    return t0 < t1 ? std::optional<double>(t0) : std::nullopt;
  };
  for (bool perspective : {false, true}) {
    Scene s(2, kSize);
    if (perspective) {
      s.spec.view.projection = Projection::Perspective;
      s.spec.view.eye = glm::dvec3(1.0) + 7.0 * glm::normalize(glm::dvec3(0.9, 0.55, 1.7));
      s.spec.view.view_plane_distance = 1.0;
      s.spec.view.left = s.spec.view.bottom = -0.33, s.spec.view.right = s.spec.view.top = 0.33;
      s.nonBackground = cv::Mat::zeros(kSize, kSize, CV_8U);
      const Camera camera = s.camera();
      for (int j = 0; j < kSize; ++j)
        for (int i = 0; i < kSize; ++i) {
          const glm::dvec2 p = camera.samplePosition(i, j);
          if (boxEntry(camera.rayThrough(p.x, p.y))) s.nonBackground.at<uint8_t>(j, i) = 255;
        }
      s.remake();
    }
    const Camera camera = s.camera();
    const double step = perspective ? 0.07 : 0.05;
    cv::Mat sd = s.floorImage();
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i) {
        if (!s.nonBackground.at<uint8_t>(j, i)) continue;
        const glm::dvec2 p = camera.samplePosition(i, j);
        const Ray r = camera.rayThrough(p.x, p.y);
        const std::optional<double> t0 = boxEntry(r);
        if (!t0) continue;
        const double d = perspective ? *t0 : camera.depth(r.origin + *t0 * r.direction);
        sd.at<float>(j, i) += float(0.01 * std::sin(2 * M_PI * d / step));
      }
    const Alignment a = s.classify(sd, perspective ? "shells around the eye" : "slices of constant depth");
    EXPECT_GE(a.depthShells.z, AlignmentOptions().zThreshold);
    EXPECT_EQ(a.depthShells.field, perspective ? "entry_distance" : "entry_depth");
    EXPECT_NEAR(a.depthShells.stepWorld, step, 0.02 * step);
    EXPECT_NEAR(a.depthShells.amplitude, 0.01, 0.003);
    EXPECT_TRUE(present(a, AlignmentLabel::View));
    EXPECT_EQ(a.label, AlignmentLabel::View);
    EXPECT_GT(a.view.share, 0.5);
    EXPECT_FALSE(present(a, AlignmentLabel::Grid));
  }
}

TEST(Alignment, RoundBlobsSmoothFieldsAndNoiseHaveNoClass) {
  const Scene s(2, kSize);
  cv::Mat blobs = s.floorImage();
  const cv::Point2d centre = s.pixel({1, 1, 1});
  for (const cv::Point2d o : {cv::Point2d{0, 0}, {-55, -25}, {50, -40}, {-30, 60}, {45, 45}})
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i) {
        const double r2 = (i - centre.x - o.x) * (i - centre.x - o.x) + (j - centre.y - o.y) * (j - centre.y - o.y);
        blobs.at<float>(j, i) += float(0.05 * std::exp(-r2 / (2 * 12.0 * 12.0)));
      }
  const Alignment a = s.classify(blobs, "5 round Gaussian blobs");
  EXPECT_TRUE(a.classes.empty());
  EXPECT_EQ(a.label, AlignmentLabel::Unaligned);
  int count = 0;
  const auto labels = s.blobs(blobs, 0.03f, count);
  ASSERT_GE(count, 5);  // the five, and specks where the noise crosses the threshold
  for (const Alignment& b : labels) EXPECT_EQ(b.label, AlignmentLabel::Unaligned);
  const Alignment noise = s.classify(s.floorImage(3), "noise alone");
  EXPECT_TRUE(noise.classes.empty());
  for (const ClassEvidence* c : {&noise.grid, &noise.tf, &noise.view, &noise.background}) EXPECT_LT(c->z, 4.0);
}

TEST(Alignment, SilhouetteRimIsBackgroundAligned) {
  const Scene s(2, kSize);
  cv::Mat sd = s.floorImage();
  cv::polylines(sd, footprintHull(s.camera(), 2.0), true, 0.05, 3);
  const Alignment a = s.classify(sd, "silhouette rim");
  EXPECT_GE(a.rim.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(a, AlignmentLabel::Background));
  EXPECT_EQ(a.label, AlignmentLabel::Background);
}

TEST(Alignment, CheckerboardSquareEdgesAreBackgroundAligned) {
  Scene s(2, kSize);
  s.spec.background.type = BackgroundType::Checkerboard;
  s.spec.background.square_size = 48;
  s.remake();
  cv::Mat sd = s.floorImage();
  // A step of 0.01 at every square edge (a pattern shifted by a pixel).
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i)
      if (((i / 48) + (j / 48)) % 2) sd.at<float>(j, i) += 0.01f;
  const Alignment a = s.classify(sd, "checkerboard edges");
  EXPECT_GE(a.background.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(a, AlignmentLabel::Background));
  EXPECT_EQ(a.label, AlignmentLabel::Background);
}

TEST(Alignment, BandOnABreakpointContourIsTfAligned) {
  // Seen down z, s = x + 2y has the iso-line x + 2y = c in the image; SD
  // steps across it (a band on one side), away from any mesh edge direction
  // (edges project to x, y and x - y = const).
  constexpr int n = 256;
  Spec spec = orthographicSpec({1, 1, 1}, {0, 0, 1}, 1.25, n, n);  // 102.4 px per unit
  const double c = 2.7;
  spec.transfer_function.points = {{0.0, {0, 0, 0}, 0.0}, {c, {1, 1, 1}, 1.0}, {9, {0, 0, 0}, 0.0}};
  const std::vector<Volume> volumes{kuhnBox(2, [](const glm::dvec3& p) { return p.x + 2 * p.y; })};
  const double ppu = n / 2.5;
  cv::Mat nonBackground = cv::Mat::zeros(n, n, CV_8U), sd = cv::Mat::zeros(n, n, CV_32F);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 2e-3f);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 w((i + 0.5) / ppu - 0.25, 2.25 - (j + 0.5) / ppu);
      if (w.x < 0 || w.x > 2 || w.y < 0 || w.y > 2) continue;
      nonBackground.at<uint8_t>(j, i) = 255;
      const double d = (w.x + 2 * w.y - c) / std::sqrt(5.0) * ppu;  // pixels from the line
      sd.at<float>(j, i) = noise(rng) + float(d > 0 && d < 12 ? 0.02 : 0.0);
    }
  const Alignment a = classifyAlignment({sd}, alignmentGeometry(spec, volumes, nonBackground), {kBenchmarkRms})[0];
  print("band on the s = 2.7 contour", a);
  EXPECT_GE(a.tf.z, AlignmentOptions().zThreshold);
  EXPECT_TRUE(present(a, AlignmentLabel::Tf));
  EXPECT_EQ(a.label, AlignmentLabel::Tf);
  // Without the breakpoint the same band has nothing to align with.
  spec.transfer_function.points = {{0.0, {0, 0, 0}, 0.0}, {9, {0, 0, 0}, 1.0}};
  const Alignment b = classifyAlignment({sd}, alignmentGeometry(spec, volumes, nonBackground), {kBenchmarkRms})[0];
  print("the same band, no breakpoint", b);
  EXPECT_FALSE(present(b, AlignmentLabel::Tf));
}

TEST(Alignment, SeveralClassesInOneImageEachWithItsShare) {
  // Lines on interior edges and rows, the rows twice as strong: both present,
  // view first.
  const Scene s(2, kSize);
  cv::Mat sd = s.floorImage();
  for (const auto& [p, q] : interiorEdges(s.volumes[0], 2.0, 5)) {
    const cv::Point2d u = s.pixel(p), v = s.pixel(q);
    cv::line(sd, cv::Point(int(std::lround(u.x * 16)), int(std::lround(u.y * 16))),
             cv::Point(int(std::lround(v.x * 16)), int(std::lround(v.y * 16))), 0.03, 1, cv::LINE_AA, 4);
  }
  for (int row = 100; row < 500; row += 37) sd.row(row) += 0.06;
  const Alignment a = s.classify(sd, "edges and rows");
  ASSERT_TRUE(present(a, AlignmentLabel::Grid));
  ASSERT_TRUE(present(a, AlignmentLabel::View));
  for (const ClassEvidence& c : a.classes) {
    EXPECT_GE(c.confidence, 1.0 - 1e-6);
    EXPECT_GT(c.share, 0.0);
    EXPECT_LE(c.share, 1.0);
  }
  EXPECT_EQ(a.label, AlignmentLabel::View);
  EXPECT_EQ(a.classes.front().label, AlignmentLabel::View);
}

TEST(Alignment, NoneFloorIsRelativeToTheBenchmark) {
  // The same lines on edges: structure against a faint benchmark, none
  // against one 1000 times brighter (RMS(SD)/RMS(B) from 3e-4 to 3e-7).
  const Scene s(2, kSize);
  cv::Mat sd = cv::Mat::zeros(kSize, kSize, CV_32F);
  cv::line(sd, s.pixel({0, 0, 1}), s.pixel({2, 2, 1}), 1e-3, 1);
  const Alignment faint = classifyAlignment({sd}, s.geometry, {kBenchmarkRms})[0];
  const Alignment bright = classifyAlignment({sd}, s.geometry, {1000 * kBenchmarkRms})[0];
  EXPECT_NEAR(faint.relativeRms, 1000 * bright.relativeRms, 1e-9 * faint.relativeRms);
  EXPECT_GT(faint.relativeRms, 10 * AlignmentOptions().noneRelativeRms);
  EXPECT_NE(faint.label, AlignmentLabel::None);
  EXPECT_EQ(bright.label, AlignmentLabel::None);
  EXPECT_TRUE(bright.classes.empty());
  EXPECT_EQ(classifyAlignment({cv::Mat::zeros(kSize, kSize, CV_32F)}, s.geometry, {kBenchmarkRms})[0].label,
            AlignmentLabel::None);
  // A signed SD counts by its magnitude.
  EXPECT_EQ(classifyAlignment({-sd}, s.geometry, {kBenchmarkRms})[0].label, faint.label);
}

TEST(Alignment, LocalCoverageIsTheWindowsShareWithinAPixelOfTheLines) {
  // One line along row 64 of a 128 x 128 region: every window that meets it
  // holds the 3 rows within a pixel of it (3/31 of the window's region pixels,
  // also where the image border clips the window); 17 rows off, none.
  cv::Mat lines = cv::Mat::zeros(128, 128, CV_8U), region(128, 128, CV_8U, cv::Scalar(255));
  lines.row(64) = 255;
  const cv::Mat c = localCoverage(lines, region);
  for (int i : {0, 5, 64, 127}) {
    EXPECT_NEAR(c.at<float>(64, i), 3.0 / 31.0, 1e-6) << i;
    EXPECT_NEAR(c.at<float>(50, i), 3.0 / 31.0, 1e-6) << i;  // 14 rows off: the window still holds the 3
    EXPECT_EQ(c.at<float>(81, i), 0.0f) << i;  // 17 rows off
  }
  // Half the region background: the share is of the region's pixels.
  region.colRange(64, 128) = 0;
  EXPECT_NEAR(localCoverage(lines, region).at<float>(64, 64), 3.0 / 31.0, 1e-6);
}

TEST(Alignment, JsonHasTheDocumentedKeys) {
  const Scene s(2, 128);
  cv::Mat sd = s.floorImage();
  sd.row(60) += 0.05;
  const Alignment a = classifyAlignment({sd}, s.geometry, {kBenchmarkRms})[0];
  const nlohmann::json j = toJson(a);
  EXPECT_EQ(j.at("label"), toString(a.label));
  ASSERT_EQ(j.at("classes").size(), a.classes.size());
  for (size_t k = 0; k < a.classes.size(); ++k) {
    EXPECT_EQ(j.at("classes")[k].at("label"), toString(a.classes[k].label));
    EXPECT_DOUBLE_EQ(j.at("classes")[k].at("confidence").get<double>(), a.classes[k].confidence);
    EXPECT_DOUBLE_EQ(j.at("classes")[k].at("share").get<double>(), a.classes[k].share);
  }
  for (const char* c : {"grid", "tf", "view", "background"})
    for (const char* key : {"z", "confidence", "share", "present"}) EXPECT_TRUE(j.at("evidence").at(c).contains(key)) << c << key;
  for (const char* c : {"grid", "tf"})
    for (const char* key : {"lines", "samples", "kink", "step", "channel_deciding"})
      EXPECT_TRUE(j.at("evidence").at(c).contains(key));
  EXPECT_TRUE(j.at("evidence").at("grid").at("breakpoint_cells").contains("kink"));
  EXPECT_TRUE(j.at("evidence").at("grid").at("varying_cells").contains("kink"));
  EXPECT_TRUE(j.at("evidence").at("grid").contains("lines_deciding"));
  EXPECT_TRUE(j.at("evidence").at("view").at("rows_columns").contains("rows"));
  EXPECT_TRUE(j.at("evidence").at("view").at("depth_shells").contains("step"));
  EXPECT_TRUE(j.at("evidence").at("background").at("rim").contains("z"));
  EXPECT_TRUE(j.contains("relative_rms"));
  EXPECT_DOUBLE_EQ(j.at("coverage").at("grid").get<double>(), a.gridCoverage);
  EXPECT_DOUBLE_EQ(j.at("coverage").at("tf").get<double>(), a.tfCoverage);
  for (auto l : {AlignmentLabel::Grid, AlignmentLabel::View, AlignmentLabel::Background, AlignmentLabel::Tf,
                 AlignmentLabel::Unaligned, AlignmentLabel::None})
    EXPECT_STRNE(toString(l), "");
}

}  // namespace
}  // namespace vkvr::harness
