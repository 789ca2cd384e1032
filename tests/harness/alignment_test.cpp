// Alignment classification on constructed structured-difference images whose
// alignment is known by construction (issue 6): lines drawn along projected
// mesh edges (grid), rows and columns (view), round blobs (unaligned), bands
// on a breakpoint iso-contour (tf), a silhouette ring and checkerboard edges
// (background), nothing (none). The pictures are drawn here from the camera
// and closed-form geometry, independently of the masks under test.
#include "alignment.h"

#include <cmath>
#include <iostream>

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

// The box [0,c]^3 of c^3 unit cubes, s = x, seen obliquely in n x n pixels,
// with its footprint and alignment masks.
struct CubeGrid {
  Spec spec;
  std::vector<Volume> volumes;
  cv::Mat nonBackground;
  AlignmentMasks masks;
};
CubeGrid cubeGrid(int c, int n) {
  CubeGrid g;
  const double half = 0.5 * c;
  g.spec = orthographicSpec({half, half, half}, {0.9, 0.55, 1.7}, double(c), n, n, {0.2, 1, 0});
  g.volumes = {kuhnBox(c, [](const glm::dvec3& p) { return p.x; })};
  g.nonBackground = footprint(Camera(g.spec.view, g.spec.image), double(c));
  g.masks = alignmentMasks(g.spec, g.volumes, g.nonBackground);
  return g;
}

// The box [0,2]^3 of 2^3 cubes (48 tets), seen obliquely so that no family of
// projected edges runs along rows or columns; s = x + 2y.
struct ObliqueBox : ::testing::Test {
  Spec spec = orthographicSpec({1, 1, 1}, {0.9, 0.55, 1.7}, 2.0, kSize, kSize, {0.2, 1, 0});
  Camera camera{spec.view, spec.image};
  std::vector<Volume> volumes{kuhnBox(2, [](const glm::dvec3& p) { return p.x + 2 * p.y; })};
  cv::Mat nonBackground;
  AlignmentMasks masks;

  ObliqueBox() {
    spec.transfer_function.points = {{-10.0, {0, 0, 0}, 0.0}, {10.0, {1, 1, 1}, 1.0}};  // no contour inside
    nonBackground = footprint(camera, 2.0);
    masks = alignmentMasks(spec, volumes, nonBackground);
  }
  // Stored pixel of a world point (pixel centres, top-left origin).
  cv::Point2d pixel(const glm::dvec3& p) const {
    const glm::dvec3 q = camera.project(p);
    return {q.x - 0.5, q.y - 0.5};
  }
  // A weak even floor of |SD| over the footprint, as a real difference has.
  // Every fifth interior edge of the tets' edge lists (edges on the box's
  // surface would be silhouette too), drawn with its true endpoints; returns
  // how many.
  int drawInteriorEdges(cv::Mat& sd) const {
    const auto& p = volumes[0].mesh.points;
    auto onSurface = [](const glm::dvec3& u, const glm::dvec3& v) {
      for (int axis = 0; axis < 3; ++axis)
        for (double side : {0.0, 2.0})
          if (u[axis] == side && v[axis] == side) return true;
      return false;
    };
    int drawn = 0, e = 0;
    for (const auto& tet : volumes[0].mesh.tets)
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          if (!onSurface(p[tet[a]], p[tet[b]]) && ++e % 5 == 0) {
            const cv::Point2d u = pixel(p[tet[a]]), v = pixel(p[tet[b]]);
            cv::line(sd, {int(std::lround(u.x)), int(std::lround(u.y))},
                     {int(std::lround(v.x)), int(std::lround(v.y))}, 0.5, 1);
            ++drawn;
          }
    return drawn;
  }
  cv::Mat floorImage(float level = 0.004f) const {
    cv::Mat sd = cv::Mat::zeros(kSize, kSize, CV_32F);
    sd.setTo(level, nonBackground);
    return sd;
  }
  Alignment classify(const cv::Mat& sd) const {
    cv::Mat masked = cv::Mat::zeros(sd.size(), CV_32F);
    sd.copyTo(masked, nonBackground);
    const Alignment a = classifyAlignment(masked, nonBackground, masks, kBenchmarkRms);
    std::cout << "  label " << toString(a.label) << "  grid " << a.scores.grid << " view " << a.scores.view
              << " background " << a.scores.background << " tf " << a.scores.tf << "  coverage grid "
              << a.coverage.grid << " background " << a.coverage.background << "  concentration grid "
              << a.concentration.grid << " background " << a.concentration.background << " tf " << a.concentration.tf
              << "  grid interior " << a.scores.gridInterior << "\n";
    return a;
  }
  std::vector<Alignment> blobs(const cv::Mat& sd, float threshold, int& count) const {
    cv::Mat labels, stats, centroids;
    count = cv::connectedComponentsWithStats(sd >= threshold, labels, stats, centroids, 8, CV_32S) - 1;
    return classifyBlobs(sd, labels, count, nonBackground, masks);
  }
};

TEST_F(ObliqueBox, LinesAlongProjectedEdgesAreGridAligned) {
  cv::Mat sd = floorImage();
  const int drawn = drawInteriorEdges(sd);
  ASSERT_GT(drawn, 20);
  const Alignment a = classify(sd);
  EXPECT_LT(a.coverage.grid, 0.5);
  EXPECT_GT(a.scores.grid, AlignmentOptions{}.ratioThreshold);
  EXPECT_LT(a.scores.view, 2.0);
  EXPECT_EQ(a.label, AlignmentLabel::Grid);
  int count = 0;
  const auto labels = blobs(sd, 0.25f, count);
  ASSERT_GT(count, 0);
  int grid = 0;
  for (const Alignment& b : labels) grid += b.label == AlignmentLabel::Grid;
  EXPECT_EQ(grid, count);
}

TEST_F(ObliqueBox, RowsAndColumnsAreViewAligned) {
  cv::Mat sd = floorImage();
  for (int row : {120, 190, 250}) sd.row(row).setTo(0.5);
  for (int col : {150, 230}) sd.col(col).setTo(0.5);
  const Alignment a = classify(sd);
  EXPECT_GT(a.scores.view, 4.0);
  EXPECT_LT(a.scores.grid, 1.5);
  EXPECT_EQ(a.label, AlignmentLabel::View);
  // One row alone, as a blob.
  cv::Mat one = floorImage();
  one.row(200).setTo(0.5);
  cv::Mat masked = cv::Mat::zeros(one.size(), CV_32F);
  one.copyTo(masked, nonBackground);
  int count = 0;
  const auto labels = blobs(masked, 0.25f, count);
  ASSERT_EQ(count, 1);
  EXPECT_EQ(labels[0].label, AlignmentLabel::View);
}

TEST_F(ObliqueBox, RoundBlobsAreUnaligned) {
  cv::Mat sd = floorImage();
  const cv::Point2d centre = pixel({1, 1, 1});
  const cv::Point2d offsets[] = {{0, 0}, {-55, -25}, {50, -40}, {-30, 60}, {45, 45}};
  for (const auto& o : offsets) {
    const cv::Point2d c = centre + o;
    for (int j = 0; j < kSize; ++j)
      for (int i = 0; i < kSize; ++i) {
        const double r2 = (i - c.x) * (i - c.x) + (j - c.y) * (j - c.y);
        sd.at<float>(j, i) += float(0.5 * std::exp(-r2 / (2 * 12.0 * 12.0)));
      }
  }
  const Alignment a = classify(sd);
  EXPECT_LT(a.scores.grid, 1.5);
  EXPECT_LT(a.scores.view, 2.0);
  EXPECT_LT(a.scores.background, 1.5);
  EXPECT_EQ(a.label, AlignmentLabel::Unaligned);
  int count = 0;
  const auto labels = blobs(sd, 0.2f, count);
  ASSERT_EQ(count, 5);
  for (const Alignment& b : labels) {
    std::cout << "  blob grid " << b.scores.grid << " view " << b.scores.view << " background "
              << b.scores.background << "\n";
    EXPECT_EQ(b.label, AlignmentLabel::Unaligned);
  }
}

TEST_F(ObliqueBox, SilhouetteRingIsBackgroundAligned) {
  // The footprint's outline, drawn from the projected corners' hull.
  cv::Mat sd = floorImage();
  cv::polylines(sd, footprintHull(camera, 2.0), true, 0.5, 2);
  const Alignment a = classify(sd);
  EXPECT_GT(a.scores.background, 4.0);
  EXPECT_LT(a.scores.gridInterior, AlignmentOptions().ratioThreshold);  // off the silhouette, nothing
  EXPECT_EQ(a.label, AlignmentLabel::Background);
}

TEST_F(ObliqueBox, SilhouetteAndInteriorEdgesAreGridAligned) {
  // The silhouette is made of projected edges: a difference on it and on the
  // interior edges follows the mesh, although the ring alone scores higher
  // on the background mask.
  cv::Mat sd = floorImage();
  cv::polylines(sd, footprintHull(camera, 2.0), true, 0.5, 2);
  ASSERT_GT(drawInteriorEdges(sd), 20);
  const Alignment a = classify(sd);
  EXPECT_GT(a.scores.background, a.scores.gridInterior);
  EXPECT_GT(a.scores.gridInterior, AlignmentOptions().ratioThreshold);
  EXPECT_EQ(a.label, AlignmentLabel::Grid);
}

TEST_F(ObliqueBox, CheckerboardSquareEdgesAreBackgroundAligned) {
  spec.background.type = BackgroundType::Checkerboard;
  spec.background.square_size = 48;
  masks = alignmentMasks(spec, volumes, nonBackground);
  cv::Mat sd = floorImage();
  for (int k = 48; k < kSize; k += 48) {
    sd.row(k).setTo(0.5);
    sd.col(k).setTo(0.5);
  }
  const Alignment a = classify(sd);
  EXPECT_GT(a.scores.background, 2.0);
  EXPECT_EQ(a.label, AlignmentLabel::Background);
}

TEST_F(ObliqueBox, NothingToSpeakOfIsNone) {
  EXPECT_EQ(classify(cv::Mat::zeros(kSize, kSize, CV_32F)).label, AlignmentLabel::None);
  // Lines on edges, but at an RMS far below the floor (1e-5 of RMS(B)).
  cv::Mat sd = floorImage(1e-7f);
  cv::line(sd, pixel({0, 0, 0}), pixel({2, 0, 0}), 1e-6, 1);
  EXPECT_EQ(classify(sd).label, AlignmentLabel::None);
  // No non-background pixel at all.
  const Alignment empty = classifyAlignment(cv::Mat::zeros(kSize, kSize, CV_32F), cv::Mat::zeros(kSize, kSize, CV_8U),
                                            masks, kBenchmarkRms);
  EXPECT_EQ(empty.label, AlignmentLabel::None);
}

TEST(Alignment, BandOnABreakpointContourIsTfAligned) {
  // Seen down z, s = x + 2y has the iso-line x + 2y = c in the image; the
  // band follows it (Gaussian across, 2 px sigma), away from any mesh edge
  // direction (edges project to x, y and x - y = const).
  constexpr int n = 256;
  Spec spec = orthographicSpec({1, 1, 1}, {0, 0, 1}, 1.25, n, n);  // 102.4 px per unit
  const double c = 2.7;
  spec.transfer_function.points = {{0.0, {0, 0, 0}, 0.0}, {c, {1, 1, 1}, 1.0}, {c, {0, 0, 0}, 0.0}, {9, {0, 0, 0}, 0.0}};
  const std::vector<Volume> volumes{kuhnBox(2, [](const glm::dvec3& p) { return p.x + 2 * p.y; })};
  const double ppu = n / 2.5;
  auto world = [&](int i, int j) { return glm::dvec2((i + 0.5) / ppu - 0.25, 2.25 - (j + 0.5) / ppu); };
  cv::Mat nonBackground = cv::Mat::zeros(n, n, CV_8U);
  cv::Mat sd = cv::Mat::zeros(n, n, CV_32F);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const glm::dvec2 w = world(i, j);
      if (w.x < 0 || w.x > 2 || w.y < 0 || w.y > 2) continue;
      nonBackground.at<uint8_t>(j, i) = 255;
      const double d = std::abs(w.x + 2 * w.y - c) / std::sqrt(5.0) * ppu;  // pixels from the line
      sd.at<float>(j, i) = float(0.01 + 0.5 * std::exp(-d * d / (2 * 2.0 * 2.0)));
    }
  const AlignmentMasks masks = alignmentMasks(spec, volumes, nonBackground);
  const Alignment a = classifyAlignment(sd, nonBackground, masks, kBenchmarkRms);
  std::cout << "  tf " << a.scores.tf << " grid " << a.scores.grid << " view " << a.scores.view << " coverage tf "
            << a.coverage.tf << " concentration tf " << a.concentration.tf << " grid " << a.concentration.grid << "\n";
  EXPECT_GT(a.scores.tf, 4.0);
  EXPECT_EQ(a.label, AlignmentLabel::Tf);
  // Without the breakpoint the same band has nothing to align with.
  spec.transfer_function.points = {{0.0, {0, 0, 0}, 0.0}, {9, {0, 0, 0}, 1.0}};
  const Alignment b =
      classifyAlignment(sd, nonBackground, alignmentMasks(spec, volumes, nonBackground), kBenchmarkRms);
  EXPECT_EQ(b.label, AlignmentLabel::Unaligned);
}

TEST(Alignment, DenseMeshMakesTheGridScoreUninformative) {
  // 8^3 cubes in 96 x 96 pixels: the edge mask covers nearly everything, so
  // even |SD| exactly on the edges cannot be told from |SD| everywhere.
  constexpr int n = 96;
  const auto [spec, volumes, nonBackground, masks] = cubeGrid(8, n);
  cv::Mat sd = cv::Mat::zeros(n, n, CV_32F);
  sd.setTo(0.5, masks.grid);
  const Alignment a = classifyAlignment(sd, nonBackground, masks, kBenchmarkRms);
  std::cout << "  coverage grid " << a.coverage.grid << " concentration " << a.concentration.grid << "\n";
  EXPECT_GT(a.coverage.grid, 0.5);
  EXPECT_LE(a.scores.grid, 1.0 / a.coverage.grid + 1e-9);
  EXPECT_NE(a.label, AlignmentLabel::Grid);
}

TEST_F(ObliqueBox, RampBendingOnAnInteriorEdgeIsGridAlignedByItsKink) {
  // SD = floor + k max(0, d), d the signed distance (px) from the projected
  // interior edge x = y = 1 of the box: linear on both sides, bending only on
  // the edge's line. Its value is not on the edge (a ramp away from it); its
  // Laplacian is nowhere else. The line runs on past the edge's ends, off the
  // mask, so the kink ratio is 1.58 (concentration 0.21), not more.
  cv::Mat sd = floorImage();
  const cv::Point2d u = pixel({1, 1, 0}), v = pixel({1, 1, 2});
  const cv::Point2d n = cv::Point2d(v.y - u.y, u.x - v.x) / cv::norm(v - u);
  for (int j = 0; j < kSize; ++j)
    for (int i = 0; i < kSize; ++i) sd.at<float>(j, i) += float(1e-3 * std::max(0.0, (cv::Point2d(i, j) - u).dot(n)));
  const Alignment a = classify(sd);
  std::cout << "  value " << a.ratios.gridValue << " kink " << a.ratios.gridKink << " concentration "
            << a.concentration.grid << "\n";
  EXPECT_LT(a.ratios.gridValue, 1.2);
  EXPECT_GT(a.ratios.gridKink, AlignmentOptions{}.ratioThreshold);
  EXPECT_EQ(a.scores.grid, a.ratios.gridKink);
  EXPECT_EQ(a.label, AlignmentLabel::Grid);
}

TEST_F(ObliqueBox, NoneFloorIsRelativeToTheBenchmark) {
  // The same lines on edges: structure against a faint benchmark, none
  // against one 1000 times brighter (RMS(SD)/RMS(B) from 3e-4 to 3e-7).
  cv::Mat sd = cv::Mat::zeros(kSize, kSize, CV_32F);
  cv::line(sd, pixel({0, 0, 1}), pixel({2, 2, 1}), 1e-3, 1);
  const Alignment faint = classifyAlignment(sd, nonBackground, masks, kBenchmarkRms);
  const Alignment bright = classifyAlignment(sd, nonBackground, masks, 1000 * kBenchmarkRms);
  EXPECT_NEAR(faint.relativeRms, 1000 * bright.relativeRms, 1e-9 * faint.relativeRms);
  EXPECT_GT(faint.relativeRms, 10 * AlignmentOptions{}.noneRelativeRms);
  EXPECT_NE(faint.label, AlignmentLabel::None);
  EXPECT_EQ(bright.label, AlignmentLabel::None);
  // A signed SD counts by its magnitude.
  EXPECT_EQ(classifyAlignment(-sd, nonBackground, masks, kBenchmarkRms).label, faint.label);
}

TEST(Alignment, ConcentrationTellsWhereTheRatioHasNoRoom) {
  // 4^3 cubes in 320 x 320 pixels: the edge mask covers between half and 90 %
  // of each window, so |SD| wholly on the edges scores a ratio below 1.5 but a
  // concentration near 1; |SD| spread evenly has concentration 0.
  constexpr int n = 320;
  const auto [spec, volumes, nonBackground, masks] = cubeGrid(4, n);
  cv::Mat sd = cv::Mat::zeros(n, n, CV_32F);
  sd.setTo(0.5, masks.grid & nonBackground);
  const Alignment on = classifyAlignment(sd, nonBackground, masks, kBenchmarkRms);
  std::cout << "  coverage " << on.coverage.grid << " ratio " << on.scores.grid << " concentration "
            << on.concentration.grid << "\n";
  ASSERT_GT(on.coverage.grid, AlignmentOptions{}.maxCoverage);
  ASSERT_LT(on.coverage.grid, AlignmentOptions{}.maxConcentrationCoverage);
  EXPECT_LT(on.scores.grid, AlignmentOptions{}.ratioThreshold * 1.5);
  EXPECT_GT(on.concentration.grid, 0.95);
  EXPECT_EQ(on.label, AlignmentLabel::Grid);
  cv::Mat even = cv::Mat::zeros(n, n, CV_32F);
  even.setTo(0.5, nonBackground);
  const Alignment spread = classifyAlignment(even, nonBackground, masks, kBenchmarkRms);
  std::cout << "  even: concentration " << spread.concentration.grid << "\n";
  EXPECT_NEAR(spread.concentration.grid, 0.0, 0.05);
  EXPECT_NE(spread.label, AlignmentLabel::Grid);
}

TEST(Alignment, JsonHasTheDocumentedKeys) {
  Alignment a;
  a.label = AlignmentLabel::Tf;
  a.scores = {1.0, 2.0, 3.0, 4.0, 5.0};
  a.coverage = {0.1, 0.2, 0.3, 0.4};
  const nlohmann::json j = toJson(a);
  EXPECT_EQ(j.at("label"), "tf");
  EXPECT_EQ(j.at("scores").at("grid"), 1.0);
  EXPECT_EQ(j.at("scores").at("view"), 2.0);
  EXPECT_EQ(j.at("scores").at("background"), 3.0);
  EXPECT_EQ(j.at("scores").at("tf"), 4.0);
  EXPECT_EQ(j.at("scores").at("grid_interior"), 5.0);
  EXPECT_EQ(j.at("coverage").at("tf"), 0.3);
  EXPECT_EQ(j.at("coverage").at("grid_interior"), 0.4);
  for (const char* key : {"grid_value", "grid_kink", "tf_value", "tf_kink"}) EXPECT_TRUE(j.at("ratios").contains(key));
  for (const char* key : {"grid", "background", "tf", "grid_interior"}) EXPECT_TRUE(j.at("concentration").contains(key));
  EXPECT_TRUE(j.contains("relative_rms"));
  for (auto l : {AlignmentLabel::Grid, AlignmentLabel::View, AlignmentLabel::Background, AlignmentLabel::Unaligned,
                 AlignmentLabel::None})
    EXPECT_STRNE(toString(l), "");
}


}  // namespace
}  // namespace vkvr::harness
