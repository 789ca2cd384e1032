#include "exact/exact_integrator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "exact/lattice_walk.h"
#include "exact/progress.h"
#include "exact/ray_walk.h"
#include "optics/cubic_piece.h"
#include "optics/optics.h"
#include "optics/trilinear_cell.h"
#include "transfer/transfer_function.h"
#include "util/error.h"
#include "util/parallel.h"

namespace vkvr {
namespace {

using bernstein::Poly;

// A piece of ray on which tau and colour are polynomials in t: linear (a
// tet's segment between transfer-function breakpoints, or a cell of cell
// data) or cubic (a trilinear cell's); front = smaller t. Bernstein
// coefficients over [t0, t1]: for a linear piece only the ends, tau[0] and
// tau[3] (colour likewise), are set.
struct Piece {
  double t0, t1;
  bool cubic;
  Poly<double, 4> tau;
  Poly<glm::dvec3, 4> color;
};

Piece linearPiece(double t0, double t1, double tau0, double tau1, const glm::dvec3& c0, const glm::dvec3& c1) {
  Piece p{t0, t1, false, {}, {}};
  p.tau[0] = tau0;
  p.tau[3] = tau1;
  p.color[0] = c0;
  p.color[3] = c1;
  return p;
}

// The cubic form of a piece (a linear one raised to degree three).
template <class T>
Poly<T, 4> asCubic(const Piece& p, const Poly<T, 4>& b) {
  if (p.cubic) return b;
  return bernstein::elevate<4>(Poly<T, 2>{b[0], b[3]});
}

struct ThreadState {
  std::vector<RayWalker::Scratch> scratch;  // per volume
  std::vector<TetSegment> segments;
  std::vector<Piece> pieces;
  std::vector<double> fractions, events, cuts;
  std::vector<TransferFunction::LinearPiece> linear;
  std::vector<CellPiece> cellPieces;
  std::vector<size_t> active;
  std::vector<PieceLight> lights;
  RayWalker::Counters counters;
  int64_t pieceCount = 0, latticeCells = 0, clearCells = 0, clearBricks = 0;
};

// One volume as the integrator walks it: by tet adjacency, or through its
// lattice cells, with the cells known to add nothing marked.
struct VolumeWalk {
  const Volume* volume = nullptr;
  std::optional<RayWalker> tets;
  std::optional<LatticeWalker> lattice;
  std::vector<uint8_t> clear;  // per lattice cell: extinction and glow vanish on its whole value range
};

// The cells of a lattice on whose value range (the corner range bounds a
// trilinear cell's values) the table gives no extinction and no glow.
std::vector<uint8_t> clearCells(const Volume& v, const TransferFunction& tf, OpticalModel model, Glow glow) {
  const RegularGrid& g = *v.lattice;
  const bool colorToo = glow == Glow::WilhelmsVanGelder && model != OpticalModel::AbsorptionOnly;
  const std::vector<TransferFunction::Interval> vanishing = tf.vanishingIntervals(colorToo);
  std::vector<uint8_t> clear(size_t(g.cellCount()), 0);
  if (vanishing.empty()) return clear;
  auto isClear = [&](double lo, double hi) {
    for (const TransferFunction::Interval& i : vanishing)
      if (i.holds(lo, hi)) return true;
    return false;
  };
  const int64_t nx = g.dims[0], nxy = nx * g.dims[1], cx = nx - 1, cy = g.dims[1] - 1, cz = g.dims[2] - 1;
  // One row of cells (fixed j, k) at a time: the range of the four samples
  // at each x first, then of two neighbouring x.
  parallelRanges(uint32_t(cy * cz), [&](uint32_t begin, uint32_t end) {
    std::vector<double> lo(static_cast<size_t>(nx)), hi(static_cast<size_t>(nx));
    for (uint32_t row = begin; row < end; ++row) {
      const int64_t j = row % cy, k = row / cy, first = cx * row;
      if (v.location == FieldLocation::Cell) {
        for (int64_t i = 0; i < cx; ++i) clear[size_t(first + i)] = isClear(v.scalar[size_t(first + i)], v.scalar[size_t(first + i)]);
        continue;
      }
      const double* s = v.scalar.data() + nx * j + nxy * k;
      for (int64_t i = 0; i < nx; ++i) {
        lo[size_t(i)] = std::min(std::min(s[i], s[i + nx]), std::min(s[i + nxy], s[i + nxy + nx]));
        hi[size_t(i)] = std::max(std::max(s[i], s[i + nx]), std::max(s[i + nxy], s[i + nxy + nx]));
      }
      for (int64_t i = 0; i < cx; ++i)
        clear[size_t(first + i)] = isClear(std::min(lo[size_t(i)], lo[size_t(i) + 1]), std::max(hi[size_t(i)], hi[size_t(i) + 1]));
    }
  });
  return clear;
}

class RayIntegrator {
 public:
  RayIntegrator(const Spec& spec, const std::vector<Volume>& volumes, const Camera& camera)
      : tf_(spec.transfer_function), model_(spec.optical_model.model), glow_(spec.optical_model.glow) {
    walks_.resize(volumes.size());
    for (size_t v = 0; v < volumes.size(); ++v) {
      VolumeWalk& w = walks_[v];
      w.volume = &volumes[v];
      if (volumes[v].trilinear()) {
        w.clear = clearCells(volumes[v], tf_, model_, glow_);
        w.lattice.emplace(volumes[v], w.clear);
      } else {
        w.tets.emplace(volumes[v], camera);
      }
    }
  }

  size_t volumeCount() const { return walks_.size(); }

  // Intensity reaching the eye along the ray (background included) and the
  // total transmittance.
  void trace(const Ray& ray, double px, double py, const glm::dvec3& background, ThreadState& ts,
             glm::dvec3& intensity, double& transmittance) const {
    ts.pieces.clear();
    ts.lights.clear();
    if (walks_.size() == 1 && walks_[0].lattice) {
      // One lattice: its cells are disjoint and in depth order, so each
      // cell's light is its own interval (the same numbers the union below
      // would add up, without collecting the pieces).
      latticeLights(walks_[0], ray, ts);
    } else {
      for (size_t v = 0; v < walks_.size(); ++v) {
        const VolumeWalk& w = walks_[v];
        if (w.lattice) {
          appendLatticePieces(w, ray, ts);
          continue;
        }
        ts.segments.clear();
        w.tets->segments(ray, px, py, ts.scratch[v], ts.segments, ts.counters);
        for (const TetSegment& s : ts.segments) appendPieces(s, ray.tMin, ray.tMax, ts);
      }
      ts.pieceCount += int64_t(ts.pieces.size());
      integrateUnion(ts);
    }
    intensity = background;
    transmittance = 1.0;
    for (auto it = ts.lights.rbegin(); it != ts.lights.rend(); ++it) {  // back to front
      intensity = it->emitted + it->transmittance * intensity;
      transmittance *= it->transmittance;
    }
  }

 private:
  // Clips a segment to [tMin, tMax] and splits it where its (linear) scalar
  // crosses a transfer-function breakpoint.
  void appendPieces(const TetSegment& seg, double tMin, double tMax, ThreadState& ts) const {
    double t0 = seg.tFront, t1 = seg.tBack, s0 = seg.sFront, s1 = seg.sBack;
    if (!(t1 > t0) || t1 <= tMin || t0 >= tMax) return;
    const double ds = (s1 - s0) / (t1 - t0);
    if (t0 < tMin) {
      s0 = seg.sFront + ds * (tMin - seg.tFront);
      t0 = tMin;
    }
    if (t1 > tMax) {
      s1 = seg.sFront + ds * (tMax - seg.tFront);
      t1 = tMax;
    }
    tf_.linearPieces(s0, s1, ts.fractions, ts.linear);
    for (const TransferFunction::LinearPiece& p : ts.linear) {
      const double ta = p.f0 == 0.0 ? t0 : t0 + p.f0 * (t1 - t0), tb = p.f1 == 1.0 ? t1 : t0 + p.f1 * (t1 - t0);
      if (tb > ta)
        ts.pieces.push_back(linearPiece(ta, tb, p.ends.atLo.extinction, p.ends.atHi.extinction, p.ends.atLo.color,
                                        p.ends.atHi.color));
    }
  }

  // The scalar segment of one lattice cell, corners gathered.
  static TrilinearSegment cellSegment(const VolumeWalk& w, const LatticeWalker::Walk& walk, LatticeSegment& seg) {
    w.lattice->locate(walk, seg);
    const Volume& v = *w.volume;
    const RegularGrid& g = *v.lattice;
    const int64_t nx = g.dims[0], nxy = nx * g.dims[1];
    const int64_t base = seg.cell.x + nx * seg.cell.y + nxy * seg.cell.z;
    TrilinearSegment t;
    for (int c = 0; c < 8; ++c)
      t.corner[size_t(c)] = v.scalar[size_t(base + (c & 1) + nx * ((c >> 1) & 1) + nxy * (c >> 2))];
    t.entry = seg.entry;
    t.exit = seg.exit;
    t.length = seg.tBack - seg.tFront;
    return t;
  }

  // Calls visit(walk, segment, cell index) for every cell of the lattice the
  // ray crosses, front to back, except the clear ones (nothing to add).
  template <class Visit>
  void forEachCell(const VolumeWalk& w, const Ray& ray, ThreadState& ts, Visit&& visit) const {
    LatticeWalker::Walk walk;
    if (!w.lattice->start(ray, walk)) return;
    LatticeSegment seg;
    while (w.lattice->next(walk, seg)) {
      ++ts.latticeCells;
      if (w.clear[size_t(seg.index)]) {
        ++ts.clearCells;
        continue;
      }
      visit(walk, seg, seg.index);
    }
    ts.clearBricks += walk.bricksSkipped;
  }

  void latticeLights(const VolumeWalk& w, const Ray& ray, ThreadState& ts) const {
    const Volume& v = *w.volume;
    forEachCell(w, ray, ts, [&](const LatticeWalker::Walk& walk, LatticeSegment& seg, int64_t c) {
      if (v.location == FieldLocation::Cell) {
        const TransferSample m = tf_.evaluate(v.scalar[size_t(c)]);
        ts.lights.push_back(integratePiece({seg.tBack - seg.tFront, m.extinction, m.extinction, m.color, m.color},
                                           model_, glow_));
      } else {
        ts.lights.push_back(integrateTrilinearSegment(cellSegment(w, walk, seg), tf_, model_, glow_, ts.cuts));
      }
    });
  }

  void appendLatticePieces(const VolumeWalk& w, const Ray& ray, ThreadState& ts) const {
    const Volume& v = *w.volume;
    forEachCell(w, ray, ts, [&](const LatticeWalker::Walk& walk, LatticeSegment& seg, int64_t c) {
      if (v.location == FieldLocation::Cell) {
        const TransferSample m = tf_.evaluate(v.scalar[size_t(c)]);
        ts.pieces.push_back(linearPiece(seg.tFront, seg.tBack, m.extinction, m.extinction, m.color, m.color));
        return;
      }
      ts.cellPieces.clear();
      cellPieces(cellSegment(w, walk, seg), tf_, ts.cuts, ts.cellPieces);
      const double len = seg.tBack - seg.tFront;
      for (const CellPiece& p : ts.cellPieces) {
        const double t0 = p.x0 == 0.0 ? seg.tFront : seg.tFront + p.x0 * len;
        const double t1 = p.x1 == 1.0 ? seg.tBack : seg.tFront + p.x1 * len;
        if (t1 > t0) ts.pieces.push_back({t0, t1, true, p.piece.tau, p.piece.color});
      }
    });
  }

  // A piece's light on its own (no other piece covers any of it).
  PieceLight integrateAlone(const Piece& p) const {
    if (p.cubic) return integratePiece(CubicRayPiece{p.t1 - p.t0, p.tau, p.color}, model_, glow_);
    return integratePiece(RayPiece{p.t1 - p.t0, p.tau[0], p.tau[3], p.color[0], p.color[3]}, model_, glow_);
  }

  // The sum of the pieces covering [e0, e1] (each covers all of it): their
  // extinctions add and so do their glows. Linear pieces alone keep the
  // closed forms of optics.h; with a cubic among them all are summed as
  // cubics (cubic_piece.h).
  PieceLight integrateCovering(const std::vector<Piece>& pieces, const std::vector<size_t>& covering, double e0,
                               double e1) const {
    bool cubic = false;
    for (size_t i : covering) cubic = cubic || pieces[i].cubic;
    // The fraction of piece p at t, exact at its own ends (the common case).
    auto fraction = [](const Piece& p, double t) {
      return t == p.t0 ? 0.0 : t == p.t1 ? 1.0 : (t - p.t0) / (p.t1 - p.t0);
    };
    if (!cubic) {
      GlowPiece sum;
      sum.length = e1 - e0;
      for (size_t i : covering) {
        const Piece& p = pieces[i];
        const double f0 = fraction(p, e0), f1 = fraction(p, e1);
        auto at = [](double f, const auto& v0, const auto& v1) {
          return f == 0.0 ? v0 : f == 1.0 ? v1 : v0 + (v1 - v0) * f;
        };
        RayPiece rp;
        rp.length = sum.length;
        rp.tauFront = at(f0, p.tau[0], p.tau[3]);
        rp.tauBack = at(f1, p.tau[0], p.tau[3]);
        rp.colorFront = at(f0, p.color[0], p.color[3]);
        rp.colorBack = at(f1, p.color[0], p.color[3]);
        const GlowPiece g = glowPieceOf(rp, glow_);
        sum.tauFront += g.tauFront;
        sum.tauBack += g.tauBack;
        for (int k = 0; k < 3; ++k) sum.glowBernstein[k] += g.glowBernstein[k];
      }
      return integrateGlowPiece(sum, model_);
    }
    CubicGlowPiece sum;
    sum.length = e1 - e0;
    for (size_t i : covering) {
      const Piece& p = pieces[i];
      const double f0 = fraction(p, e0), f1 = fraction(p, e1);
      const CubicRayPiece rp{sum.length, bernstein::restrict(asCubic(p, p.tau), f0, f1),
                             bernstein::restrict(asCubic(p, p.color), f0, f1)};
      const CubicGlowPiece g = glowPieceOf(rp, glow_);
      for (size_t k = 0; k < 4; ++k) sum.tau[k] += g.tau[k];
      for (size_t k = 0; k < 7; ++k) sum.glow[k] += g.glow[k];
    }
    return integrateGlowPiece(sum, model_);
  }

  // The union of all pieces, front to back: on each interval between
  // consecutive piece ends, extinction and glow of the pieces covering it add.
  void integrateUnion(ThreadState& ts) const {
    auto& pieces = ts.pieces;
    // One volume's walks give pieces in depth order that touch end to end:
    // each is then an interval of its own, integrated directly (the same
    // numbers the general sweep below would add up, without its sorting).
    bool disjoint = true;
    for (size_t i = 1; i < pieces.size() && disjoint; ++i) disjoint = pieces[i].t0 >= pieces[i - 1].t1;
    if (disjoint) {
      for (const Piece& p : pieces) ts.lights.push_back(integrateAlone(p));
      return;
    }
    std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.t0 < b.t0; });
    ts.events.clear();
    for (const Piece& p : pieces) {
      ts.events.push_back(p.t0);
      ts.events.push_back(p.t1);
    }
    std::sort(ts.events.begin(), ts.events.end());
    ts.events.erase(std::unique(ts.events.begin(), ts.events.end()), ts.events.end());
    ts.active.clear();
    size_t next = 0;
    for (size_t e = 0; e + 1 < ts.events.size(); ++e) {
      const double e0 = ts.events[e], e1 = ts.events[e + 1];
      while (next < pieces.size() && pieces[next].t0 <= e0) ts.active.push_back(next++);
      std::erase_if(ts.active, [&](size_t i) { return pieces[i].t1 <= e0; });
      if (ts.active.empty()) continue;
      ts.lights.push_back(integrateCovering(pieces, ts.active, e0, e1));
    }
  }

  TransferFunction tf_;
  OpticalModel model_;
  Glow glow_;
  std::vector<VolumeWalk> walks_;
};

void refuseWhatCannotBeIntegrated(const Spec& spec) {
  const std::string file = spec.source.string();
  if (!spec.objects.empty())
    throw InputError(file, "/objects", "the exact integrator renders volumes only; remove the objects");
  if (spec.lighting.model != "none")
    throw InputError(file, "/lighting/model", "the exact integrator renders unshaded volumes (\"none\")");
  if (spec.transfer_function.color_model != "rgb")
    throw InputError(file, "/transfer_function/color_model",
                     "the exact integrator needs \"rgb\" (colour must be linear between entries)");
  if (spec.transfer_function.points.empty())
    throw InputError(file, "/transfer_function/points", "at least one entry");
}

}  // namespace

ImageRGBA renderExact(const Spec& spec, const std::vector<Volume>& volumes, const ExactOptions& options,
                      ExactStats* stats) {
  refuseWhatCannotBeIntegrated(spec);
  const auto start = std::chrono::steady_clock::now();
  const Camera camera(spec.view, spec.image);
  const RayIntegrator integrator(spec, volumes, camera);
  const int width = spec.image.width, height = spec.image.height;
  const int n = std::max(1, spec.image.samples_per_pixel);
  ImageRGBA image(width, height);

  int threads = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, std::max(1, height));
  std::atomic<int> nextRow{0}, rowsDone{0};
  std::vector<ThreadState> states(static_cast<size_t>(threads));

  // Each pixel is computed alone by whichever thread takes its row, with the
  // same operations in the same order: the image is independent of threads.
  auto work = [&](ThreadState& ts) {
    ts.scratch.resize(integrator.volumeCount());
    for (int j; (j = nextRow.fetch_add(1)) < height;) {
      for (int i = 0; i < width; ++i) {
        const glm::dvec3 background = backgroundColor(spec.background, i, j);
        const glm::dvec2 centre = camera.samplePosition(i, j);
        glm::dvec3 rgb(0.0);
        double alpha = 0.0;
        for (int b = 0; b < n; ++b)
          for (int a = 0; a < n; ++a) {
            const double px = n == 1 ? centre.x : centre.x + (a + 0.5) / n - 0.5;
            const double py = n == 1 ? centre.y : centre.y + (b + 0.5) / n - 0.5;
            glm::dvec3 intensity;
            double transmittance;
            integrator.trace(camera.rayThrough(px, py), px, py, background, ts, intensity, transmittance);
            rgb += intensity;
            alpha += 1.0 - transmittance;
          }
        const double inv = 1.0 / (double(n) * n);
        float* out = image.at(i, j);
        out[0] = float(rgb.r * inv);
        out[1] = float(rgb.g * inv);
        out[2] = float(rgb.b * inv);
        out[3] = float(alpha * inv);
      }
      rowsDone.fetch_add(1);
    }
  };

  ProgressBar bar("exact", height, options.progress);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(work, std::ref(states[size_t(t)]));
  while (options.progress && rowsDone.load() < height) {
    bar.show(rowsDone.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (auto& t : pool) t.join();
  bar.finish();

  if (stats) {
    *stats = ExactStats{};
    stats->rays = int64_t(width) * height * n * n;
    for (const ThreadState& ts : states) {
      stats->walks += ts.counters.walks;
      stats->steps += ts.counters.steps;
      stats->degenerateSteps += ts.counters.degenerateSteps;
      stats->pieces += ts.pieceCount;
      stats->latticeCells += ts.latticeCells;
      stats->clearCells += ts.clearCells;
      stats->clearBricks += ts.clearBricks;
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

}  // namespace vkvr
