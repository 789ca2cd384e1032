#include "exact/lattice_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvr {

LatticeWalker::LatticeWalker(const Volume& volume)
    : grid_(*volume.lattice),
      coords_(volume.lattice->coords.data()),
      latticeFromWorldLinear_(glm::inverse(glm::dmat3(volume.worldFromLattice))),
      worldOrigin_(volume.worldFromLattice[3]) {}

double LatticeWalker::cellCoordinate(const Walk& w, int a, double t) const {
  const std::vector<double>& c = coords_[a];
  const int i = w.cell[a];
  const double u = (w.origin[a] + t * w.direction[a] - c[size_t(i)]) / (c[size_t(i) + 1] - c[size_t(i)]);
  return std::clamp(u, 0.0, 1.0);
}

bool LatticeWalker::start(const Ray& ray, Walk& w) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  w.origin = latticeFromWorldLinear_ * (ray.origin - worldOrigin_);
  w.direction = latticeFromWorldLinear_ * ray.direction;
  double tEnter = -kInf, tLeave = kInf;
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& c = coords_[a];
    const int n = int(c.size());
    const double d = w.direction[a];
    if (d == 0) {
      if (w.origin[a] < c.front() || w.origin[a] > c.back()) return false;
      w.step[a] = 0;
      w.inverseDirection[a] = 0;
      continue;
    }
    w.step[a] = d > 0 ? 1 : -1;
    w.inverseDirection[a] = 1 / d;
    const double first = wall(w, a, d > 0 ? 0 : n - 1), last = wall(w, a, d > 0 ? n - 1 : 0);
    tEnter = std::max(tEnter, first);
    tLeave = std::min(tLeave, last);
  }
  w.t = std::max(tEnter, ray.tMin);
  w.tEnd = std::min(tLeave, ray.tMax);
  if (!(w.t < w.tEnd)) return false;
  w.onWall = 0;
  for (int a = 0; a < 3; ++a) {
    const std::vector<double>& c = coords_[a];
    const int cells = int(c.size()) - 1;
    int lo = 0, hi = cells - 1;  // the answer lies in [lo, hi]
    if (w.step[a] == 0) {        // the last cell with c_i <= o_a (below it on the last wall)
      while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (c[size_t(mid)] <= w.origin[a]) lo = mid;
        else hi = mid - 1;
      }
      w.cell[a] = lo;
      w.tNext[a] = kInf;
      continue;
    }
    if (w.step[a] > 0) {  // the last cell whose lower wall is at or before t
      while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (wall(w, a, mid) <= w.t) lo = mid;
        else hi = mid - 1;
      }
      w.cell[a] = lo;
      w.tNext[a] = wall(w, a, lo + 1);
      if (wall(w, a, lo) == w.t) w.onWall |= 1 << a;
    } else {  // the first cell whose upper wall is at or before t
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (wall(w, a, mid + 1) <= w.t) hi = mid;
        else lo = mid + 1;
      }
      w.cell[a] = lo;
      w.tNext[a] = wall(w, a, lo);
      if (wall(w, a, lo + 1) == w.t) w.onWall |= 1 << a;
    }
  }
  return true;
}

bool LatticeWalker::next(Walk& w, LatticeSegment& out) const {
  while (w.t < w.tEnd) {
    const double t1 = std::min(std::min(std::min(w.tNext.x, w.tNext.y), w.tNext.z), w.tEnd);
    out.tFront = w.t;
    out.tBack = t1;
    out.cell = w.cell;
    int leaving = 0;  // axes whose wall is crossed at t1
    for (int a = 0; a < 3; ++a) {
      if (w.tNext[a] == t1) leaving |= 1 << a;
      out.entry[a] = (w.onWall >> a) & 1 ? (w.step[a] > 0 ? 0.0 : 1.0) : cellCoordinate(w, a, w.t);
      out.exit[a] = (leaving >> a) & 1 ? (w.step[a] > 0 ? 1.0 : 0.0) : cellCoordinate(w, a, t1);
    }
    for (int a = 0; a < 3; ++a) {
      if (!((leaving >> a) & 1)) continue;
      w.cell[a] += w.step[a];
      const int cells = int(coords_[a].size()) - 1;
      if (w.cell[a] < 0 || w.cell[a] >= cells) {
        w.tEnd = t1;  // left the lattice
        w.tNext[a] = std::numeric_limits<double>::infinity();
        continue;
      }
      w.tNext[a] = wall(w, a, w.step[a] > 0 ? w.cell[a] + 1 : w.cell[a]);
    }
    w.onWall = leaving;
    const bool positive = t1 > w.t;
    w.t = t1;
    if (positive) return true;
  }
  return false;
}

}  // namespace vkvr
