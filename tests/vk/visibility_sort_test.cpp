// Visibility orders against their definitions: on a convex acyclic mesh every
// interior face's rear cell precedes its front cell (MPVO), no cycle is
// reported; a constructed cyclic "behind" relation is detected and broken;
// the radix sort equals a stable comparison sort.
#include <algorithm>
#include <numeric>
#include <random>

#include <gtest/gtest.h>

#include "pt_test_scenes.h"
#include "vk/pt/visibility_sort.h"

namespace vkvr::pt {
namespace {

// For every interior face, the cell on the far side of the face from the eye
// must come first. Returns the number of violated faces.
int64_t violations(const Volume& v, const std::vector<uint32_t>& order, const Viewpoint& view) {
  std::vector<size_t> rank(order.size());
  for (size_t i = 0; i < order.size(); ++i) rank[order[i]] = i;
  int64_t bad = 0;
  for (size_t t = 0; t < v.mesh.tets.size(); ++t)
    for (int k = 0; k < 4; ++k) {
      const int32_t nb = v.topology.neighbor[t][k];
      if (nb < 0) continue;
      const auto f = tetFace(v.mesh.tets[t], k);
      const auto& P = v.mesh.points;
      const glm::dvec3 n = glm::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]);
      const double side = view.perspective ? glm::dot(n, view.eye - P[f[0]]) : glm::dot(n, view.toEye);
      if (side < 0 && rank[size_t(nb)] > rank[t]) ++bad;  // nb is behind t but drawn later
    }
  return bad;
}

TEST(VisibilitySort, MpvoOrdersEveryFaceOfAConvexMeshBothProjections) {
  const Volume v = test::shuffled(test::cubeVolume(5, [](const glm::dvec3&) { return 0.0; }), 3);
  for (bool perspective : {false, true}) {
    const Viewpoint view{{0.7, 1.9, 3.1}, glm::normalize(glm::dvec3(0.7, 1.9, 3.1)), perspective};
    const SortResult r = visibilityOrder(VisibilitySort::Mpvonc, v.mesh.points, v.mesh.tets, v.topology, view);
    ASSERT_EQ(r.order.size(), v.mesh.tets.size());
    std::vector<uint32_t> sorted = r.order;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);  // a permutation
    EXPECT_EQ(r.cyclesBroken, 0);
    EXPECT_EQ(violations(v, r.order, view), 0);
    // The other orders are not exact here: they violate faces (the test can fail).
    const auto none = visibilityOrder(VisibilitySort::None, v.mesh.points, v.mesh.tets, v.topology, view);
    EXPECT_GT(violations(v, none.order, view), 100);
  }
}

TEST(VisibilitySort, CyclesAreDetectedAndBroken) {
  // Three tets whose topology says each lies behind the next: face 1 of tet i
  // (facing away from the eye) is glued to face 0 of tet i+1 (facing the eye).
  Volume v;
  const glm::dvec3 base[4] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i) {
    for (const auto& p : base) v.mesh.points.push_back(p + glm::dvec3(3.0 * i, 0, 0));
    v.mesh.tets.push_back({4 * i, 4 * i + 1, 4 * i + 2, 4 * i + 3});
  }
  const Viewpoint view{{0.2, 0.2, 10}, {0, 0, 1}, false};
  // Pick, in each tet, a face whose outward normal points toward the eye (F)
  // and one pointing away (B); glue B(i) to F(i+1) in a ring.
  int front = -1, back = -1;
  for (int k = 0; k < 4; ++k) {
    const auto f = tetFace(v.mesh.tets[0], k);
    const auto& P = v.mesh.points;
    const double s = glm::dot(glm::cross(P[f[1]] - P[f[0]], P[f[2]] - P[f[0]]), view.toEye);
    if (s > 1e-9) front = k;
    if (s < -1e-9) back = k;
  }
  ASSERT_GE(front, 0);
  ASSERT_GE(back, 0);
  v.topology.neighbor.assign(3, {-1, -1, -1, -1});
  for (int i = 0; i < 3; ++i) {
    v.topology.neighbor[i][back] = (i + 1) % 3;
    v.topology.neighbor[(i + 1) % 3][front] = i;
  }
  const SortResult r = visibilityOrder(VisibilitySort::Mpvonc, v.mesh.points, v.mesh.tets, v.topology, view);
  EXPECT_EQ(r.order.size(), 3u);
  EXPECT_EQ(r.cyclesBroken, 1);
}

TEST(VisibilitySort, RadixSortEqualsAStableSortDescending) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1e3f, 1e3f);
  std::vector<float> keys(100000);
  for (auto& k : keys) k = u(rng);
  for (size_t i = 0; i < 1000; ++i) keys[i * 7] = keys[i];  // ties
  keys[5] = -0.0f;
  keys[6] = 0.0f;
  std::vector<uint32_t> expect(keys.size());
  std::iota(expect.begin(), expect.end(), 0u);
  std::stable_sort(expect.begin(), expect.end(), [&](uint32_t a, uint32_t b) { return keys[a] > keys[b]; });
  const auto got = radixSortDescending(keys);
  ASSERT_EQ(got.size(), expect.size());
  for (size_t i = 0; i < got.size(); ++i) ASSERT_EQ(keys[got[i]], keys[expect[i]]) << i;
  // Stable: equal keys keep their input order.
  for (size_t i = 1; i < got.size(); ++i) {
    if (keys[got[i]] == keys[got[i - 1]] && !(keys[got[i]] == 0.0f)) {
      ASSERT_LT(got[i - 1], got[i]);
    }
  }
}

TEST(VisibilitySort, CentroidIsFarthestFirst) {
  const Volume v = test::cubeVolume(3, [](const glm::dvec3&) { return 0.0; });
  const Viewpoint view{{0, 0, 5}, {0, 0, 1}, false};
  const auto r = visibilityOrder(VisibilitySort::Centroid, v.mesh.points, v.mesh.tets, v.topology, view);
  const auto depth = centroidDepths(v.mesh.points, v.mesh.tets, view);
  for (size_t i = 1; i < r.order.size(); ++i) EXPECT_GE(depth[r.order[i - 1]], depth[r.order[i]]);
}

}  // namespace
}  // namespace vkvr::pt
