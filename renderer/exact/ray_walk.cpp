#include "exact/ray_walk.h"

#include <algorithm>
#include <cmath>

namespace vkvr {
namespace {

// Outward windings of the faces of a positive tet (the order tetFace uses).
constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

// The ray's side of edge p -> q (p, q relative to the ray origin). Callers
// always pass the lower vertex id first, so each edge has one value.
inline double edgeSide(const glm::dvec3& d, const glm::dvec3& p, const glm::dvec3& q) {
  return glm::dot(d, glm::cross(p, q));
}

// +1 when sorting the three ids is an even permutation of the given winding.
int windingParity(int32_t a, int32_t b, int32_t c) {
  const int inversions = (a > b) + (a > c) + (b > c);
  return inversions % 2 == 0 ? 1 : -1;
}

// Local vertex indices of face k of tet v, ascending by global id, and the
// sign that makes the sorted-order edge values positive on exit.
struct SortedFace {
  int l[3];
  int exitSign;
};
SortedFace sortedFace(const std::array<int32_t, 4>& v, int k) {
  SortedFace f{{kFace[k][0], kFace[k][1], kFace[k][2]}, windingParity(v[kFace[k][0]], v[kFace[k][1]], v[kFace[k][2]])};
  // Three compare-swaps: this runs up to three times per tet step.
  auto order = [&](int& x, int& y) {
    if (v[y] < v[x]) std::swap(x, y);
  };
  order(f.l[0], f.l[1]);
  order(f.l[1], f.l[2]);
  order(f.l[0], f.l[1]);
  return f;
}

}  // namespace

std::vector<std::array<glm::dvec3, 3>> RayWalker::faceCorners(const Volume& volume) {
  std::vector<std::array<glm::dvec3, 3>> corners;
  const auto& tets = volume.mesh.tets;
  const auto& pts = volume.mesh.points;
  for (const auto* list : {&volume.topology.boundary, &volume.topology.nonmanifold})
    for (const auto& bf : *list) {
      const auto& v = tets[size_t(bf.tet)];
      const SortedFace sf = sortedFace(v, bf.face);
      corners.push_back({pts[size_t(v[sf.l[0]])], pts[size_t(v[sf.l[1]])], pts[size_t(v[sf.l[2]])]});
    }
  return corners;
}

RayWalker::RayWalker(const Volume& volume, const Camera& camera)
    : volume_(volume), bins_(camera, faceCorners(volume)) {
  const auto& tets = volume.mesh.tets;
  auto addFace = [&](const TetTopology::BoundaryFace& bf) {
    const auto& v = tets[size_t(bf.tet)];
    const SortedFace sf = sortedFace(v, bf.face);
    faces_.push_back({bf.tet, bf.face, int8_t(sf.exitSign), {v[sf.l[0]], v[sf.l[1]], v[sf.l[2]]}});
  };
  for (const auto& bf : volume.topology.boundary) addFace(bf);
  for (const auto& bf : volume.topology.nonmanifold) addFace(bf);
}

void RayWalker::segments(const Ray& ray, double px, double py, Scratch& sc, std::vector<TetSegment>& out,
                         Counters& counters) const {
  const auto& pts = volume_.mesh.points;
  const bool cell = volume_.location == FieldLocation::Cell;
  const glm::dvec3 d = ray.direction;
  if (sc.stamp.size() != volume_.mesh.tets.size()) sc.stamp.assign(volume_.mesh.tets.size(), 0);
  if (++sc.ray == 0) {  // wrapped: forget every stamp
    std::fill(sc.stamp.begin(), sc.stamp.end(), 0);
    sc.ray = 1;
  }
  sc.hits.clear();
  auto test = [&](int32_t f) {
    const Face& face = faces_[size_t(f)];
    const glm::dvec3 qa = pts[size_t(face.v[0])] - ray.origin, qb = pts[size_t(face.v[1])] - ray.origin,
                     qc = pts[size_t(face.v[2])] - ray.origin;
    const double wa = edgeSide(d, qb, qc), wb = -edgeSide(d, qa, qc), wc = edgeSide(d, qa, qb);
    const double sg = face.exitSign, sum = wa + wb + wc;
    // Entering: the ray is on the inner side of all three edges (ties included).
    if (!(sg * wa <= 0 && sg * wb <= 0 && sg * wc <= 0 && sg * sum < 0)) return;
    const double t = (wa * glm::dot(qa, d) + wb * glm::dot(qb, d) + wc * glm::dot(qc, d)) / sum;
    const auto& sc_ = volume_.scalar;
    const double s = cell ? sc_[size_t(face.tet)]
                          : (wa * sc_[size_t(face.v[0])] + wb * sc_[size_t(face.v[1])] + wc * sc_[size_t(face.v[2])]) / sum;
    sc.hits.push_back({t, s, face.tet, face.face});
  };
  bins_.forEach(px, py, test);
  std::sort(sc.hits.begin(), sc.hits.end(), [](const Scratch::Hit& x, const Scratch::Hit& y) {
    return x.t != y.t ? x.t < y.t : x.tet != y.tet ? x.tet < y.tet : x.face < y.face;
  });
  // A volume's tets do not overlap, so an entry before the last walk's exit is
  // the same entry seen again through another face (a ray through a boundary
  // edge or vertex). An entry at the exit is a real re-entry (blocks that
  // touch without sharing vertices, faces with hanging vertices): computed
  // from another face's edges, its t can fall a few ulps before the exit, so
  // entries within a relative 1e-9 of the exit count as re-entries.
  double exitedAt = -INFINITY;
  for (const Scratch::Hit& hit : sc.hits) {
    if (hit.t > ray.tMax) break;
    const double tolerance = 1e-9 * std::max(1.0, std::abs(exitedAt));
    if (hit.t < exitedAt - tolerance || sc.stamp[size_t(hit.tet)] == sc.ray) continue;
    const size_t first = out.size();
    walk(ray, hit, sc, out, counters);
    if (out.size() > first) exitedAt = std::max(exitedAt, out.back().tBack);
  }
}

void RayWalker::walk(const Ray& ray, const Scratch::Hit& entry, Scratch& sc, std::vector<TetSegment>& out,
                     Counters& counters) const {
  const auto& tets = volume_.mesh.tets;
  const auto& pts = volume_.mesh.points;
  const auto& scalar = volume_.scalar;
  const auto& neighbor = volume_.topology.neighbor;
  const bool cell = volume_.location == FieldLocation::Cell;
  const glm::dvec3 d = ray.direction;
  int32_t tet = entry.tet;
  int kin = entry.face;
  double tIn = entry.t, sIn = entry.s;
  ++counters.walks;
  // The face just crossed, carried into the next tet (Plücker-style walks
  // compute only the three edges to the new corner): its corners' ids,
  // positions relative to the origin, and the ray's side of its edges. The
  // carried values are the ones recomputing would give, bit for bit.
  int32_t carriedId[3] = {-1, -1, -1};
  glm::dvec3 carriedQ[3];
  double carriedE[3][3] = {};
  for (;;) {
    sc.stamp[size_t(tet)] = sc.ray;
    ++counters.steps;
    // The next tet is one of these three; fetching them now overlaps the
    // cache misses of a large mesh with this step's arithmetic.
    for (int k = 0; k < 4; ++k) {
      const int32_t n = neighbor[size_t(tet)][size_t(k)];
      if (k == kin || n < 0) continue;
      __builtin_prefetch(&neighbor[size_t(n)]);
      __builtin_prefetch(&tets[size_t(n)]);
      __builtin_prefetch(&sc.stamp[size_t(n)]);
    }
    const auto& v = tets[size_t(tet)];
    int from[4] = {-1, -1, -1, -1};  // carried slot of each corner
    for (int i = 0; i < 4; ++i)
      for (int c = 0; c < 3; ++c)
        if (v[i] == carriedId[c]) from[i] = c;
    glm::dvec3 q[4];
    for (int i = 0; i < 4; ++i) q[i] = from[i] >= 0 ? carriedQ[from[i]] : pts[size_t(v[i])] - ray.origin;
    double e[4][4];
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        e[i][j] = e[j][i] = from[i] >= 0 && from[j] >= 0 ? carriedE[from[i]][from[j]]
                            : v[i] < v[j]                 ? edgeSide(d, q[i], q[j])
                                                          : edgeSide(d, q[j], q[i]);

    // Exit face: the one (not the entry) the ray leaves through; strict
    // inside beats a tie on an edge, and among ties the lowest face wins.
    int exitFace = -1;
    SortedFace exitSf{};
    double w[3] = {0, 0, 0};
    bool strict = false;
    for (int k = 0; k < 4 && !strict; ++k) {
      if (k == kin) continue;
      const SortedFace sf = sortedFace(v, k);
      const double wk[3] = {e[sf.l[1]][sf.l[2]], -e[sf.l[0]][sf.l[2]], e[sf.l[0]][sf.l[1]]};
      const double a = sf.exitSign * wk[0], b = sf.exitSign * wk[1], c = sf.exitSign * wk[2];
      if (!(a >= 0 && b >= 0 && c >= 0 && a + b + c > 0)) continue;
      strict = a > 0 && b > 0 && c > 0;
      if (exitFace < 0 || strict) {
        exitFace = k;
        exitSf = sf;
        std::copy(wk, wk + 3, w);
      }
    }
    if (exitFace < 0) {
      // Only when the ray lies in a face plane to rounding: leave through the
      // face it is least outside of.
      ++counters.degenerateSteps;
      double best = -INFINITY;
      for (int k = 0; k < 4; ++k) {
        if (k == kin) continue;
        const SortedFace sf = sortedFace(v, k);
        const double wk[3] = {e[sf.l[1]][sf.l[2]], -e[sf.l[0]][sf.l[2]], e[sf.l[0]][sf.l[1]]};
        const double m = std::min({sf.exitSign * wk[0], sf.exitSign * wk[1], sf.exitSign * wk[2]});
        if (m > best) {
          best = m;
          exitFace = k;
          exitSf = sf;
          std::copy(wk, wk + 3, w);
        }
      }
    }
    const double sum = w[0] + w[1] + w[2];
    double tOut = tIn, sOut = sIn;
    if (sum != 0) {
      const int* l = exitSf.l;
      tOut = (w[0] * glm::dot(q[l[0]], d) + w[1] * glm::dot(q[l[1]], d) + w[2] * glm::dot(q[l[2]], d)) / sum;
      if (!cell)
        sOut = (w[0] * scalar[size_t(v[l[0]])] + w[1] * scalar[size_t(v[l[1]])] + w[2] * scalar[size_t(v[l[2]])]) / sum;
    }
    tOut = std::max(tOut, tIn);
    if (cell) sIn = sOut = scalar[size_t(tet)];
    out.push_back({tIn, tOut, sIn, sOut, tet});

    const int32_t next = neighbor[size_t(tet)][size_t(exitFace)];
    if (next < 0 || tOut > ray.tMax) return;
    // A convex cell is crossed once; a revisit could only come from rounding.
    if (sc.stamp[size_t(next)] == sc.ray) return;
    kin = -1;
    for (int k = 0; k < 4; ++k)
      if (neighbor[size_t(next)][size_t(k)] == tet) kin = k;
    if (kin < 0) return;
    for (int a = 0; a < 3; ++a) {
      carriedId[a] = v[exitSf.l[a]];
      carriedQ[a] = q[exitSf.l[a]];
      for (int b = 0; b < 3; ++b) carriedE[a][b] = e[exitSf.l[a]][exitSf.l[b]];
    }
    tet = next;
    tIn = tOut;
    sIn = sOut;
  }
}

}  // namespace vkvr
