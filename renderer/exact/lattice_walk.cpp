#include "exact/lattice_walk.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvr {

LatticeWalker::LatticeWalker(const Volume& volume, const std::vector<uint8_t>& clear)
    : grid_(*volume.lattice),
      coords_(volume.lattice->coords.data()),
      latticeFromWorldLinear_(glm::inverse(glm::dmat3(volume.worldFromLattice))),
      worldOrigin_(volume.worldFromLattice[3]),
      cellStride_{1, int64_t(volume.lattice->dims[0] - 1),
                  int64_t(volume.lattice->dims[0] - 1) * (volume.lattice->dims[1] - 1)} {
  for (size_t a = 0; a < 3; ++a) {
    const std::vector<double>& c = coords_[a];
    for (size_t i = 0; i + 1 < c.size(); ++i) inverseSpacing_[a].push_back(1.0 / (c[i + 1] - c[i]));
    cells_[a] = int(c.size()) - 1;
    bricks_[a] = (cells_[a] + kBrick - 1) / kBrick;
  }
  if (clear.empty()) return;
  clearBricks_.assign(size_t(bricks_[0] * bricks_[1] * bricks_[2]), 1);
  size_t c = 0;
  for (int k = 0; k < cells_[2]; ++k)
    for (int j = 0; j < cells_[1]; ++j)
      for (int i = 0; i < cells_[0]; ++i, ++c)
        if (!clear[c]) clearBricks_[size_t(brickOf({i, j, k}))] = 0;
}

void LatticeWalker::skipBrick(Walk& w) const {
  ++w.bricksSkipped;
  // The brick's walls ahead, and the nearest of them.
  int exitWall[3];
  double tExit = w.tEnd;
  for (int a = 0; a < 3; ++a) {
    if (w.step[a] == 0) continue;
    const int first = w.cell[a] / kBrick * kBrick;
    exitWall[a] = w.step[a] > 0 ? std::min(first + kBrick, cells_[size_t(a)]) : first;
    tExit = std::min(tExit, wall(w, a, exitWall[a]));
  }
  if (tExit >= w.tEnd) {
    w.t = w.tEnd;  // the rest of the ray lies in the brick
    return;
  }
  w.onWall = 0;
  for (int a = 0; a < 3; ++a) {
    if (w.step[a] == 0) continue;
    int& c = w.cell[a];
    if (wall(w, a, exitWall[a]) == tExit) {
      c = w.step[a] > 0 ? exitWall[a] : exitWall[a] - 1;  // beyond the exit wall
    } else if (w.step[a] > 0) {  // the last wall at or before tExit
      while (wall(w, a, c + 1) <= tExit) ++c;
    } else {
      while (wall(w, a, c) <= tExit) --c;
    }
    if (c < 0 || c >= cells_[size_t(a)]) {
      w.t = w.tEnd = tExit;  // left the lattice
      return;
    }
    w.next[a] = w.step[a] > 0 ? c + 1 : c;
    w.tNext[a] = wall(w, a, w.next[a]);
    if (wall(w, a, w.step[a] > 0 ? c : c + 1) == tExit) w.onWall |= 1 << a;
  }
  w.index = w.cell.x * cellStride_[0] + w.cell.y * cellStride_[1] + w.cell.z * cellStride_[2];
  w.t = tExit;
}

double LatticeWalker::cellCoordinate(const Walk& w, int a, int i, double t) const {
  const double u = (w.origin[a] + t * w.direction[a] - coords_[a][size_t(i)]) * inverseSpacing_[size_t(a)][size_t(i)];
  return std::clamp(u, 0.0, 1.0);
}

void LatticeWalker::locate(const Walk& w, LatticeSegment& s) const {
  for (int a = 0; a < 3; ++a) {
    const int i = s.cell[a];
    s.entry[a] = (s.entryWalls >> a) & 1 ? (w.step[a] > 0 ? 0.0 : 1.0) : cellCoordinate(w, a, i, s.tFront);
    s.exit[a] = (s.exitWalls >> a) & 1 ? (w.step[a] > 0 ? 1.0 : 0.0) : cellCoordinate(w, a, i, s.tBack);
  }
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
      w.next[a] = 0;
      continue;
    }
    if (w.step[a] > 0) {  // the last cell whose lower wall is at or before t
      while (lo < hi) {
        const int mid = (lo + hi + 1) / 2;
        if (wall(w, a, mid) <= w.t) lo = mid;
        else hi = mid - 1;
      }
      w.cell[a] = lo;
      w.next[a] = lo + 1;
      w.tNext[a] = wall(w, a, lo + 1);
      if (wall(w, a, lo) == w.t) w.onWall |= 1 << a;
    } else {  // the first cell whose upper wall is at or before t
      while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (wall(w, a, mid + 1) <= w.t) hi = mid;
        else lo = mid + 1;
      }
      w.cell[a] = lo;
      w.next[a] = lo;
      w.tNext[a] = wall(w, a, lo);
      if (wall(w, a, lo + 1) == w.t) w.onWall |= 1 << a;
    }
  }
  w.index = w.cell.x * cellStride_[0] + w.cell.y * cellStride_[1] + w.cell.z * cellStride_[2];
  return true;
}

}  // namespace vkvr
