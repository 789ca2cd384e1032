#include "vk/pt/visibility_sort.h"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <queue>
#include <thread>

#include "util/parallel.h"

namespace vkvr::pt {

std::vector<float> centroidDepths(const std::vector<glm::dvec3>& points,
                                  const std::vector<std::array<int32_t, 4>>& tets, const Viewpoint& view) {
  std::vector<float> keys(tets.size());
  parallelRanges(uint32_t(tets.size()), [&](uint32_t begin, uint32_t end) {
    for (uint32_t t = begin; t < end; ++t) {
      const auto& v = tets[t];
      const glm::dvec3 c = 0.25 * (points[v[0]] + points[v[1]] + points[v[2]] + points[v[3]]);
      keys[t] = float(glm::dot(c - view.eye, -view.toEye));
    }
  });
  return keys;
}

namespace {
// An order-preserving map float -> uint32: a < b exactly when orderedBits(a) < orderedBits(b).
uint32_t orderedBits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return (b & 0x80000000u) ? ~b : (b | 0x80000000u);
}
}  // namespace

std::vector<uint32_t> radixSortDescending(const std::vector<float>& keys) {
  const size_t n = keys.size();
  // Inverted, so that ascending bits = descending keys.
  std::vector<uint32_t> bits(n);
  for (size_t i = 0; i < n; ++i) bits[i] = ~orderedBits(keys[i]);
  std::vector<uint32_t> idx(n), tmp(n);
  std::iota(idx.begin(), idx.end(), 0u);
  const unsigned threads = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  const size_t block = (n + threads - 1) / threads;
  std::vector<std::array<size_t, 256>> hist(threads);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = 8 * pass;
    auto digit = [&](uint32_t i) { return (bits[i] >> shift) & 0xFFu; };
    // Each thread counts its block; prefix sums over (digit, thread) keep the sort stable.
    auto count = [&](unsigned t) {
      hist[t].fill(0);
      for (size_t i = t * block; i < std::min(n, (t + 1) * block); ++i) ++hist[t][digit(idx[i])];
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(count, t);
    count(0);
    for (auto& th : pool) th.join();
    size_t sum = 0;
    for (int d = 0; d < 256; ++d)
      for (unsigned t = 0; t < threads; ++t) {
        const size_t c = hist[t][d];
        hist[t][d] = sum;
        sum += c;
      }
    auto scatter = [&](unsigned t) {
      auto offsets = hist[t];
      for (size_t i = t * block; i < std::min(n, (t + 1) * block); ++i) tmp[offsets[digit(idx[i])]++] = idx[i];
    };
    pool.clear();
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(scatter, t);
    scatter(0);
    for (auto& th : pool) th.join();
    idx.swap(tmp);
  }
  return idx;
}

namespace {

SortResult mpvonc(const std::vector<glm::dvec3>& points, const std::vector<std::array<int32_t, 4>>& tets,
                  const TetTopology& topology, const Viewpoint& view) {
  const size_t n = tets.size();
  const std::vector<float> depth = centroidDepths(points, tets, view);
  // behind[t]: neighbours that must be drawn before t (they lie behind a shared
  // face); bit k of inFront[t]: the neighbour across face k lies in front of t.
  // For face k of t, t is in front of its neighbour when the eye lies on t's
  // side of the face plane, i.e. the outward normal of face k points away from
  // the eye. One sign per face and side, in parallel.
  std::vector<int32_t> behind(n, 0);
  std::vector<uint8_t> inFront(n, 0);
  parallelRanges(uint32_t(n), [&](uint32_t begin, uint32_t end) {
    for (uint32_t t = begin; t < end; ++t)
      for (int k = 0; k < 4; ++k) {
        if (topology.neighbor[t][k] < 0) continue;
        const auto f = tetFace(tets[t], k);
        const glm::dvec3 a = points[f[0]], b = points[f[1]], c = points[f[2]];
        const glm::dvec3 normal = glm::cross(b - a, c - a);  // outward
        const double side = view.perspective ? glm::dot(normal, view.eye - a) : glm::dot(normal, view.toEye);
        // Negative: the eye is inside t's half-space, so the neighbour is behind t.
        if (side < 0) ++behind[t];
        else if (side > 0) inFront[t] |= uint8_t(1u << k);
      }
  });

  // Ready cells, farthest first (ties: the larger index); the depth travels
  // with the index as one integer key, its float bits mapped to keep the order.
  std::priority_queue<uint64_t> ready;
  auto push = [&](uint32_t t) { ready.push(uint64_t(orderedBits(depth[t])) << 32 | t); };
  for (size_t t = 0; t < n; ++t)
    if (behind[t] == 0) push(uint32_t(t));

  SortResult r;
  r.order.reserve(n);
  std::vector<char> done(n, 0);
  // Stalled-cycle fallback: remaining cells by depth, farthest first.
  std::vector<uint32_t> byDepth;
  size_t fallback = 0;
  while (r.order.size() < n) {
    if (ready.empty()) {
      if (byDepth.empty()) byDepth = radixSortDescending(depth);
      while (done[byDepth[fallback]]) ++fallback;
      ++r.cyclesBroken;
      behind[byDepth[fallback]] = 0;
      push(byDepth[fallback]);
    }
    const uint32_t t = uint32_t(ready.top());
    ready.pop();
    if (done[t]) continue;
    done[t] = 1;
    r.order.push_back(t);
    for (int k = 0; k < 4; ++k) {
      const int32_t nb = topology.neighbor[t][k];
      // t is behind nb when nb is in front of t across this face.
      if (nb >= 0 && !done[nb] && (inFront[t] >> k & 1u) && --behind[nb] == 0) push(uint32_t(nb));
    }
  }
  return r;
}

}  // namespace

SortResult visibilityOrder(VisibilitySort sort, const std::vector<glm::dvec3>& points,
                           const std::vector<std::array<int32_t, 4>>& tets, const TetTopology& topology,
                           const Viewpoint& view) {
  SortResult r;
  switch (sort) {
    case VisibilitySort::None:
      r.order.resize(tets.size());
      std::iota(r.order.begin(), r.order.end(), 0u);
      return r;
    case VisibilitySort::Centroid:
      r.order = radixSortDescending(centroidDepths(points, tets, view));
      return r;
    case VisibilitySort::Mpvonc:
      return mpvonc(points, tets, topology, view);
  }
  return r;
}

}  // namespace vkvr::pt
