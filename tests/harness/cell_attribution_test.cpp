// Blob -> cells, checked against an independent answer: a tet covers a
// pixel exactly when the pixel's ray (camera.h's rayThrough) passes through
// the tet, found here by clipping the ray against the tet's four face planes.
#include "cell_attribution.h"

#include <algorithm>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "constructed_scene.h"

namespace vkvr::harness {
namespace {

using vkvr::testing::kuhnBox;
using vkvr::testing::orthographicSpec;

// Does the ray through stored pixel (i, j) meet the (convex) tet's interior?
bool rayHitsTet(const Camera& camera, const TetMesh& mesh, const std::array<int32_t, 4>& tet, int i, int j) {
  const glm::dvec2 s = camera.samplePosition(i, j);
  const Ray ray = camera.rayThrough(s.x, s.y);
  double t0 = -1e30, t1 = 1e30;
  for (int k = 0; k < 4; ++k) {
    // Face k's plane, normal pointing towards vertex k (inside).
    const glm::dvec3 a = mesh.points[tet[(k + 1) % 4]], b = mesh.points[tet[(k + 2) % 4]],
                     c = mesh.points[tet[(k + 3) % 4]];
    glm::dvec3 n = glm::cross(b - a, c - a);
    if (glm::dot(n, mesh.points[tet[k]] - a) < 0) n = -n;
    const double dn = glm::dot(n, ray.direction), dist = glm::dot(n, ray.origin - a);
    if (dn == 0.0) {
      if (dist < 0) return false;
      continue;
    }
    const double t = -dist / dn;
    if (dn > 0) t0 = std::max(t0, t);
    else t1 = std::min(t1, t);
  }
  return t0 < t1;
}

class Attribution : public ::testing::TestWithParam<std::tuple<Projection, ImageOrigin>> {};

TEST_P(Attribution, BlobsGetExactlyTheTetsTheirRaysPassThrough) {
  const auto [projection, origin] = GetParam();
  constexpr int n = 48;
  Spec spec = orthographicSpec({1, 1, 1}, {0.9, 0.55, 1.7}, 2.0, n, n, {0.2, 1, 0});
  spec.image.origin = origin;
  if (projection == Projection::Perspective) {
    spec.view.projection = Projection::Perspective;
    spec.view.view_plane_distance = 10.0;  // the ortho framing at the target, 10 units away
  }
  const Camera camera(spec.view, spec.image);
  const std::vector<Volume> volumes{kuhnBox(2, [](const glm::dvec3& p) { return p.z; })};
  // Three blobs: a 3 x 3 square, an L, a single pixel; one pixel off the mesh.
  cv::Mat labels = cv::Mat::zeros(n, n, CV_32S);
  labels(cv::Rect(20, 20, 3, 3)).setTo(1);
  labels(cv::Rect(10, 30, 6, 1)).setTo(2);
  labels(cv::Rect(10, 24, 1, 6)).setTo(2);
  labels.at<int32_t>(28, 34) = 3;
  labels.at<int32_t>(0, 0) = 4;
  const auto cells = attributeCells(camera, volumes, labels, 4);
  ASSERT_EQ(cells.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    std::set<int32_t> expected;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (labels.at<int32_t>(j, i) == k + 1)
          for (size_t t = 0; t < volumes[0].mesh.tets.size(); ++t)
            if (rayHitsTet(camera, volumes[0].mesh, volumes[0].mesh.tets[t], i, j)) expected.insert(int32_t(t));
    std::vector<int32_t> got;
    for (const CellRef& c : cells[size_t(k)]) {
      EXPECT_EQ(c.volume, 0);
      got.push_back(c.tet);
    }
    EXPECT_EQ(got, std::vector<int32_t>(expected.begin(), expected.end())) << "blob " << k + 1;
    if (k < 3) {
      EXPECT_FALSE(got.empty()) << "blob " << k + 1;
    }
  }
  EXPECT_TRUE(cells[3].empty());  // the corner pixel sees no cell
}

INSTANTIATE_TEST_SUITE_P(ProjectionsAndOrigins, Attribution,
                         ::testing::Combine(::testing::Values(Projection::Orthographic, Projection::Perspective),
                                            ::testing::Values(ImageOrigin::TopLeft, ImageOrigin::BottomLeft)));

TEST(Attribution, TetsOutsideTheDepthRangeAreLeftOut) {
  const Spec spec = orthographicSpec({0, 0, 0}, {0, 0, 1}, 1.0, 16, 16);
  const Camera camera(spec.view, spec.image);
  std::vector<Volume> volumes(1);
  // The same triangle footprint at depth 10 (in range) and depth 200 (beyond far = 100).
  volumes[0].mesh.points = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {0, 0, -0.5},
                            {-1, -1, -190}, {1, -1, -190}, {0, 1, -190}, {0, 0, -190.5}};
  volumes[0].mesh.tets = {{0, 1, 2, 3}, {4, 5, 6, 7}};
  const cv::Mat labels(16, 16, CV_32S, cv::Scalar(1));
  const auto cells = attributeCells(camera, volumes, labels, 1);
  ASSERT_EQ(cells[0].size(), 1u);
  EXPECT_EQ(cells[0][0].tet, 0);
}

TEST(Attribution, JsonIdsNumberAllGridsInOrder) {
  std::vector<Volume> volumes(2);
  volumes[0].mesh.tets.resize(5);
  volumes[1].mesh.tets.resize(3);
  const nlohmann::json j = cellsJson({{0, 4}, {1, 0}, {1, 2}}, volumes);
  EXPECT_EQ(j.at("count"), 3);
  EXPECT_EQ(j.at("ids"), nlohmann::json::array({4, 5, 7}));
  EXPECT_FALSE(j.contains("ids_truncated"));
  const nlohmann::json capped = cellsJson({{0, 4}, {1, 0}, {1, 2}}, volumes, 2);
  EXPECT_EQ(capped.at("count"), 3);
  EXPECT_EQ(capped.at("ids"), nlohmann::json::array({4, 5}));
  EXPECT_EQ(capped.at("ids_truncated"), true);
}

}  // namespace
}  // namespace vkvr::harness
