#include "exact/exact_integrator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "exact/lattice_walk.h"
#include "exact/progress.h"
#include "exact/ray_walk.h"
#include "exact/surface_hits.h"
#include "optics/cubic_piece.h"
#include "optics/optics.h"
#include "optics/shading.h"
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
//
// A shaded piece whose lighting varies along it (a point light, or the
// gradient of a trilinear cell) carries what the factors need: the world
// gradient along it (quadratic in x; constant in a tet) and the world
// positions of its ends. Where the factors are constant along a piece (a
// tet lit by directional lights only) they are folded into its colours when
// it is made (shadedColor), and it is integrated as an unshaded one.
struct PieceShading {
  bool varying = false;
  Poly<glm::dvec3, 3> gradient{};
  glm::dvec3 p0{0.0}, p1{0.0};

  // The same over the fractions [f0, f1] of the piece.
  PieceShading restricted(double f0, double f1) const {
    if (!varying || (f0 == 0.0 && f1 == 1.0)) return *this;
    return {true, bernstein::restrict(gradient, f0, f1), p0 + f0 * (p1 - p0), p0 + f1 * (p1 - p0)};
  }
};

struct Piece {
  double t0, t1;
  bool cubic;
  Poly<double, 4> tau;
  Poly<glm::dvec3, 4> color;
  PieceShading shading;
};

// A crossing of a semi-transparent isosurface: composited there.
struct SurfaceEvent {
  double t;
  int object;
  glm::dvec3 color;
  double opacity;
};

Piece linearPiece(double t0, double t1, double tau0, double tau1, const glm::dvec3& c0, const glm::dvec3& c1) {
  Piece p{t0, t1, false, {}, {}, {}};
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

// One term of a sum of glows on an interval (integrateShaded).
struct GlowTerm {
  Poly<double, 4> tau;
  Poly<glm::dvec3, 4> color;
  PieceShading shading;
};

struct ThreadState {
  std::vector<RayWalker::Scratch> scratch;                  // per volume
  std::vector<std::vector<RayWalker::Scratch>> isoScratch;  // per isosurface, per volume of its field
  std::vector<TetSegment> segments;
  std::vector<Piece> pieces;
  std::vector<double> fractions, events, cuts, roots;
  std::vector<TransferFunction::LinearPiece> linear;
  std::vector<CellPiece> cellPieces;
  std::vector<size_t> active;
  std::vector<PieceLight> lights;
  std::vector<double> lightEnds;  // the back end (larger t) of each light's interval
  std::vector<SurfaceEvent> surfaceEvents;
  std::vector<GlowTerm> terms;
  glm::dvec3 toEye{0.0};  // the ray's, -direction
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
  bool shaded = false;         // lit: its glow is shaded by lighting
  std::vector<glm::dvec3> gradients;  // tets, where shaded or an isosurface's field: per tet
  glm::dmat3 gradientToWorld{1.0};    // lattices: world gradient = this * (lattice-coordinate gradient)
};

// clear: a lattice's clear cells (clearCells), stepped over; empty: none.
VolumeWalk makeWalk(const Volume& v, const Camera& camera, bool needGradients, std::vector<uint8_t> clear) {
  VolumeWalk w;
  w.volume = &v;
  if (v.trilinear()) {
    w.clear = std::move(clear);
    w.lattice.emplace(v, w.clear);
    w.gradientToWorld = glm::transpose(glm::inverse(glm::dmat3(v.worldFromLattice)));
  } else {
    w.tets.emplace(v, camera);
    if (needGradients) w.gradients = tetGradients(v.mesh, v.scalar);
  }
  return w;
}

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

// An opaque mesh as the integrator hits it.
struct SurfaceWalk {
  const OpaqueSurface* surface = nullptr;
  std::optional<SurfaceHits> hits;
};

// An isosurface's field as the integrator crosses it.
struct IsoWalk {
  const IsosurfaceField* field = nullptr;
  std::vector<VolumeWalk> walks;
};

class RayIntegrator {
 public:
  RayIntegrator(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                const Camera& camera)
      : tf_(spec.transfer_function), model_(spec.optical_model.model), glow_(spec.optical_model.glow) {
    if (spec.lighting.model != "none") illumination_ = illuminationOf(spec.lighting, camera.w());
    for (size_t v = 0; v < volumes.size(); ++v) {
      const bool shaded = gridShaded(spec, volumes[v].grid);
      walks_.push_back(makeWalk(volumes[v], camera, shaded,
                                volumes[v].trilinear() ? clearCells(volumes[v], tf_, model_, glow_)
                                                       : std::vector<uint8_t>{}));
      walks_.back().shaded = shaded;
    }
    for (const OpaqueSurface& s : objects.surfaces) {
      surfaces_.emplace_back();
      surfaces_.back().surface = &s;
      surfaces_.back().hits.emplace(s.mesh, camera);
    }
    for (const IsosurfaceField& f : objects.isosurfaces) {
      IsoWalk iso;
      iso.field = &f;
      for (const Volume& v : f.volumes) iso.walks.push_back(makeWalk(v, camera, true, {}));  // every cell: no clear space for a level set
      isosurfaces_.push_back(std::move(iso));
    }
  }

  void prepare(ThreadState& ts) const {
    ts.scratch.resize(walks_.size());
    ts.isoScratch.resize(isosurfaces_.size());
    for (size_t i = 0; i < isosurfaces_.size(); ++i) ts.isoScratch[i].resize(isosurfaces_[i].walks.size());
  }

  // Intensity reaching the eye along the ray (background included) and the
  // total transmittance.
  void trace(const Ray& ray, double px, double py, const glm::dvec3& background, ThreadState& ts,
             glm::dvec3& intensity, double& transmittance) const {
    ts.pieces.clear();
    ts.lights.clear();
    ts.lightEnds.clear();
    ts.surfaceEvents.clear();
    // The first opaque surface ends the ray: the volume in front of it is
    // integrated over it as over a background, and nothing passes it.
    Ray front = ray;
    glm::dvec3 behind = background;
    double behindTransmittance = 1.0;
    if (!surfaces_.empty() || !isosurfaces_.empty())
      surfaceCrossings(ray, px, py, ts, front.tMax, behind, behindTransmittance);
    if (walks_.size() == 1 && walks_[0].lattice && !walks_[0].shaded && ts.surfaceEvents.empty()) {
      // One lattice: its cells are disjoint and in depth order, so each
      // cell's light is its own interval (the same numbers the union below
      // would add up, without collecting the pieces).
      latticeLights(walks_[0], front, ts);
    } else {
      for (size_t v = 0; v < walks_.size(); ++v) {
        const VolumeWalk& w = walks_[v];
        if (w.lattice) {
          appendLatticePieces(w, front, ts);
          continue;
        }
        ts.segments.clear();
        w.tets->segments(front, px, py, ts.scratch[v], ts.segments, ts.counters);
        for (const TetSegment& s : ts.segments) appendPieces(w, s, front, ts);
      }
      ts.pieceCount += int64_t(ts.pieces.size());
      integrateUnion(front, ts);
    }
    intensity = behind;
    transmittance = behindTransmittance;
    // Back to front; each isosurface crossing where it lies among the lights.
    size_t e = ts.surfaceEvents.size();
    auto composite = [&](const SurfaceEvent& ev) {
      intensity = ev.opacity * ev.color + (1 - ev.opacity) * intensity;
      transmittance *= 1 - ev.opacity;
    };
    for (size_t i = ts.lights.size(); i-- > 0;) {
      while (e > 0 && ts.surfaceEvents[e - 1].t >= ts.lightEnds[i]) composite(ts.surfaceEvents[--e]);
      intensity = ts.lights[i].emitted + ts.lights[i].transmittance * intensity;
      transmittance *= ts.lights[i].transmittance;
    }
    while (e > 0) composite(ts.surfaceEvents[--e]);
  }

 private:
  // A surface's colour, lit where it is shaded.
  glm::dvec3 surfaceShade(const glm::dvec3& color, bool shaded, const std::optional<glm::dvec3>& normal,
                          const glm::dvec3& position, const Ray& ray) const {
    if (!shaded || !normal) return color;
    return surfaceColor(color, lightFactors(*illumination_, *normal, position, -ray.direction));
  }

  // The opaque surfaces and isosurfaces along the ray: the nearest opaque
  // one (ties: the earlier object) cuts tEnd and gives what lies behind the
  // volume in front of it; semi-transparent crossings in front of it become
  // ts.surfaceEvents, ascending (ties: the earlier object in front).
  void surfaceCrossings(const Ray& ray, double px, double py, ThreadState& ts, double& tEnd, glm::dvec3& behind,
                        double& behindTransmittance) const {
    int nearestObject = -1;
    auto take = [&](double t, int object, const glm::dvec3& color) {
      if (t < tEnd || (t == tEnd && object < nearestObject)) {
        tEnd = t;
        nearestObject = object;
        behind = color;
        behindTransmittance = 0.0;
      }
    };
    for (const SurfaceWalk& sw : surfaces_) {
      SurfaceHits::Hit hit;
      if (!sw.hits->nearest(ray, px, py, ray.tMin, tEnd, hit)) continue;
      const TriangleMesh& mesh = sw.surface->mesh;
      glm::dvec3 n = faceNormal(mesh, size_t(hit.triangle));
      if (sw.surface->vertexNormals) {
        const auto& c = mesh.cornerNormals[size_t(hit.triangle)];
        n = hit.weight[0] * c[0] + hit.weight[1] * c[1] + hit.weight[2] * c[2];
      }
      const double len = glm::length(n);
      const std::optional<glm::dvec3> normal = len > 0 ? std::optional<glm::dvec3>(n / len) : std::nullopt;
      const glm::dvec3 p = ray.origin + hit.t * ray.direction;
      take(hit.t, sw.surface->object, surfaceShade(sw.surface->color, sw.surface->shaded, normal, p, ray));
    }
    for (size_t i = 0; i < isosurfaces_.size(); ++i) {
      const IsosurfaceField& f = *isosurfaces_[i].field;
      if (f.opacity < 1) continue;
      isoCrossings(isosurfaces_[i], ray, px, py, tEnd, ts.isoScratch[i], ts, [&](double t, const glm::dvec3& g) {
        const glm::dvec3 p = ray.origin + t * ray.direction;
        take(t, f.object, surfaceShade(f.color, f.shaded, gradientNormal(g, 0.0), p, ray));
      });
    }
    for (size_t i = 0; i < isosurfaces_.size(); ++i) {
      const IsosurfaceField& f = *isosurfaces_[i].field;
      if (f.opacity == 1) continue;
      isoCrossings(isosurfaces_[i], ray, px, py, tEnd, ts.isoScratch[i], ts, [&](double t, const glm::dvec3& g) {
        const glm::dvec3 p = ray.origin + t * ray.direction;
        ts.surfaceEvents.push_back({t, f.object, surfaceShade(f.color, f.shaded, gradientNormal(g, 0.0), p, ray), f.opacity});
      });
    }
    std::sort(ts.surfaceEvents.begin(), ts.surfaceEvents.end(), [](const SurfaceEvent& a, const SurfaceEvent& b) {
      return a.t != b.t ? a.t < b.t : a.object > b.object;  // composited from the back: the earlier object in front
    });
  }

  // Calls crossing(t, world gradient) for every t in [tMin, tEnd) where the
  // ray crosses the level set s = v of the field: in each linear tet where
  // the segment's end values lie on both sides of v, or its back end on v
  // (so a crossing on a face counts once, in the tet it leaves); in each
  // lattice cell at every root of its cubic (the trilinear isolation) and
  // at its back end if it lies on v. A segment on which s is v throughout
  // lies in the surface, which is not crossed there.
  template <class Crossing>
  void isoCrossings(const IsoWalk& iso, const Ray& ray, double px, double py, double tEnd,
                    std::vector<RayWalker::Scratch>& scratch, ThreadState& ts, Crossing&& crossing) const {
    const double v = iso.field->value;
    Ray r = ray;
    r.tMax = tEnd;
    for (size_t k = 0; k < iso.walks.size(); ++k) {
      const VolumeWalk& w = iso.walks[k];
      if (w.tets) {
        ts.segments.clear();
        w.tets->segments(r, px, py, scratch[k], ts.segments, ts.counters);
        for (const TetSegment& seg : ts.segments) {
          const double a = seg.sFront - v, b = seg.sBack - v;
          double t;
          if ((a < 0 && b > 0) || (a > 0 && b < 0)) t = seg.tFront + a / (a - b) * (seg.tBack - seg.tFront);
          else if (b == 0 && a != 0) t = seg.tBack;
          else continue;
          if (t >= ray.tMin && t < tEnd) crossing(t, w.gradients[size_t(seg.tet)]);
        }
        continue;
      }
      LatticeWalker::Walk walk;
      if (!w.lattice->start(r, walk)) continue;
      LatticeSegment seg;
      while (w.lattice->next(walk, seg)) {
        const TrilinearSegment cell = cellSegment(w, walk, seg);
        const Poly<double, 4> sAlong = scalarAlong(cell);
        ts.roots.clear();
        bernstein::levelRoots(sAlong, v, ts.roots);
        if (sAlong[3] == v && !(sAlong[0] == v && sAlong[1] == v && sAlong[2] == v)) ts.roots.push_back(1.0);
        for (double x : ts.roots) {
          const double t = x == 1.0 ? seg.tBack : seg.tFront + x * (seg.tBack - seg.tFront);
          if (!(t >= ray.tMin && t < tEnd)) continue;
          crossing(t, worldGradient(w, seg.cell, cellGradient(cell.corner, cell.entry + x * (cell.exit - cell.entry))));
        }
      }
    }
  }

  // A lattice-coordinate... gradient in cell coordinates, in world terms.
  glm::dvec3 worldGradient(const VolumeWalk& w, const glm::ivec3& cell, const glm::dvec3& cellGradient) const {
    const RegularGrid& g = *w.volume->lattice;
    glm::dvec3 perLattice;
    for (int a = 0; a < 3; ++a)
      perLattice[a] = cellGradient[a] / (g.coords[a][size_t(cell[a]) + 1] - g.coords[a][size_t(cell[a])]);
    return w.gradientToWorld * perLattice;
  }

  // Clips a segment to [tMin, tMax] and splits it where its (linear) scalar
  // crosses a transfer-function breakpoint; shades the pieces where the
  // volume is lit (folding constant factors into the colours).
  void appendPieces(const VolumeWalk& w, const TetSegment& seg, const Ray& ray, ThreadState& ts) const {
    const double tMin = ray.tMin, tMax = ray.tMax;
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
    std::optional<glm::dvec3> normal;
    std::optional<LightFactors> constant;
    if (w.shaded) {
      normal = gradientNormal(w.gradients[size_t(seg.tet)], illumination_->gradientFloor);
      if (normal && !illumination_->hasPointLights())
        constant = lightFactors(*illumination_, *normal, ray.origin, -ray.direction);
    }
    tf_.linearPieces(s0, s1, ts.fractions, ts.linear);
    for (const TransferFunction::LinearPiece& p : ts.linear) {
      const double ta = p.f0 == 0.0 ? t0 : t0 + p.f0 * (t1 - t0), tb = p.f1 == 1.0 ? t1 : t0 + p.f1 * (t1 - t0);
      if (!(tb > ta)) continue;
      const TransferSample &lo = p.ends.atLo, &hi = p.ends.atHi;
      if (constant) {
        ts.pieces.push_back(linearPiece(ta, tb, lo.extinction, hi.extinction,
                                        shadedColor(lo.color, lo.extinction, *constant, glow_),
                                        shadedColor(hi.color, hi.extinction, *constant, glow_)));
        continue;
      }
      ts.pieces.push_back(linearPiece(ta, tb, lo.extinction, hi.extinction, lo.color, hi.color));
      if (normal) {  // point lights: the factors vary along the piece
        const glm::dvec3 g = w.gradients[size_t(seg.tet)];
        ts.pieces.back().shading = {true, {g, g, g}, ray.origin + ta * ray.direction, ray.origin + tb * ray.direction};
      }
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
      ts.lightEnds.push_back(seg.tBack);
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
      const TrilinearSegment cell = cellSegment(w, walk, seg);
      ts.cellPieces.clear();
      cellPieces(cell, tf_, ts.cuts, ts.cellPieces);
      PieceShading shading;
      if (w.shaded) {  // the analytic gradient of the trilinear interpolant, in world terms
        shading.varying = true;
        shading.gradient = gradientAlong(cell);
        for (glm::dvec3& g : shading.gradient) g = worldGradient(w, seg.cell, g);
        shading.p0 = ray.origin + seg.tFront * ray.direction;
        shading.p1 = ray.origin + seg.tBack * ray.direction;
      }
      const double len = seg.tBack - seg.tFront;
      for (const CellPiece& p : ts.cellPieces) {
        const double t0 = p.x0 == 0.0 ? seg.tFront : seg.tFront + p.x0 * len;
        const double t1 = p.x1 == 1.0 ? seg.tBack : seg.tFront + p.x1 * len;
        if (t1 > t0) ts.pieces.push_back({t0, t1, true, p.piece.tau, p.piece.color, shading.restricted(p.x0, p.x1)});
      }
    });
  }

  // The sum of the glows of terms (each over the whole interval, of length
  // len), shaded where lit, with their extinctions added: integrated by
  // cubic_piece.h's integrateGlowFunction, cut where a term's lighting is
  // not smooth.
  PieceLight integrateShaded(const std::vector<GlowTerm>& terms, double len, ThreadState& ts) const {
    const Illumination& il = *illumination_;
    Poly<double, 4> tau{};
    glm::dvec3 bound(0.0);
    ts.cuts.clear();
    for (const GlowTerm& t : terms) {
      double tauMax = 0;
      glm::dvec3 colorMax(0.0);
      for (size_t k = 0; k < 4; ++k) {
        tau[k] += t.tau[k];
        tauMax = std::max(tauMax, std::fabs(t.tau[k]));
        colorMax = glm::max(colorMax, glm::abs(t.color[k]));
      }
      const glm::dvec3 glowMax = glow_ == Glow::WilliamsMax ? colorMax * tauMax : colorMax;
      bound += t.shading.varying ? glowMax * glm::max(il.maxDiffuse(), glm::dvec3(1.0)) + tauMax * il.maxSpecular()
                                 : glowMax;
      if (t.shading.varying) shadingBreaks(il, t.shading.gradient, t.shading.p0, t.shading.p1, ts.toEye, ts.cuts);
    }
    std::sort(ts.cuts.begin(), ts.cuts.end());
    ts.cuts.erase(std::unique(ts.cuts.begin(), ts.cuts.end()), ts.cuts.end());
    auto glowAt = [&](double x) {
      glm::dvec3 sum(0.0);
      for (const GlowTerm& t : terms) {
        const double tauX = bernstein::evaluate(t.tau, x);
        const glm::dvec3 c = bernstein::evaluate(t.color, x);
        const glm::dvec3 g = glow_ == Glow::WilliamsMax ? c * tauX : c;
        const std::optional<glm::dvec3> n =
            t.shading.varying ? gradientNormal(bernstein::evaluate(t.shading.gradient, x), il.gradientFloor)
                              : std::nullopt;
        if (!n) {
          sum += g;
          continue;
        }
        const LightFactors f = lightFactors(il, *n, t.shading.p0 + x * (t.shading.p1 - t.shading.p0), ts.toEye);
        sum += g * f.diffuse + tauX * f.specular;
      }
      return sum;
    };
    return integrateGlowFunction(len, tau, bound, ts.cuts, model_, glowAt);
  }

  // A piece's light on its own (no other piece covers any of it).
  PieceLight integrateAlone(const Piece& p, ThreadState& ts) const {
    if (p.shading.varying) {
      ts.terms.assign(1, {asCubic(p, p.tau), asCubic(p, p.color), p.shading});
      return integrateShaded(ts.terms, p.t1 - p.t0, ts);
    }
    if (p.cubic) return integratePiece(CubicRayPiece{p.t1 - p.t0, p.tau, p.color}, model_, glow_);
    return integratePiece(RayPiece{p.t1 - p.t0, p.tau[0], p.tau[3], p.color[0], p.color[3]}, model_, glow_);
  }

  // The sum of the pieces covering [e0, e1] (each covers all of it): their
  // extinctions add and so do their glows. Linear pieces alone keep the
  // closed forms of optics.h; with a cubic among them all are summed as
  // cubics (cubic_piece.h); with a varying shading among them, by
  // integrateShaded.
  PieceLight integrateCovering(const std::vector<Piece>& pieces, const std::vector<size_t>& covering, double e0,
                               double e1, ThreadState& ts) const {
    bool cubic = false, varying = false;
    for (size_t i : covering) {
      cubic = cubic || pieces[i].cubic;
      varying = varying || pieces[i].shading.varying;
    }
    // The fraction of piece p at t, exact at its own ends (the common case).
    auto fraction = [](const Piece& p, double t) {
      return t == p.t0 ? 0.0 : t == p.t1 ? 1.0 : (t - p.t0) / (p.t1 - p.t0);
    };
    if (varying) {
      ts.terms.clear();
      for (size_t i : covering) {
        const Piece& p = pieces[i];
        const double f0 = fraction(p, e0), f1 = fraction(p, e1);
        ts.terms.push_back({bernstein::restrict(asCubic(p, p.tau), f0, f1),
                            bernstein::restrict(asCubic(p, p.color), f0, f1), p.shading.restricted(f0, f1)});
      }
      return integrateShaded(ts.terms, e1 - e0, ts);
    }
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
  // consecutive piece ends (and isosurface crossings), extinction and glow of
  // the pieces covering it add.
  void integrateUnion(const Ray& ray, ThreadState& ts) const {
    auto& pieces = ts.pieces;
    ts.toEye = -ray.direction;
    // One volume's walks give pieces in depth order that touch end to end:
    // each is then an interval of its own, integrated directly (the same
    // numbers the general sweep below would add up, without its sorting).
    bool disjoint = ts.surfaceEvents.empty();
    for (size_t i = 1; i < pieces.size() && disjoint; ++i) disjoint = pieces[i].t0 >= pieces[i - 1].t1;
    if (disjoint) {
      for (const Piece& p : pieces) {
        ts.lights.push_back(integrateAlone(p, ts));
        ts.lightEnds.push_back(p.t1);
      }
      return;
    }
    std::stable_sort(pieces.begin(), pieces.end(), [](const Piece& a, const Piece& b) { return a.t0 < b.t0; });
    ts.events.clear();
    for (const Piece& p : pieces) {
      ts.events.push_back(p.t0);
      ts.events.push_back(p.t1);
    }
    for (const SurfaceEvent& e : ts.surfaceEvents) ts.events.push_back(e.t);  // composited between intervals
    std::sort(ts.events.begin(), ts.events.end());
    ts.events.erase(std::unique(ts.events.begin(), ts.events.end()), ts.events.end());
    ts.active.clear();
    size_t next = 0;
    for (size_t e = 0; e + 1 < ts.events.size(); ++e) {
      const double e0 = ts.events[e], e1 = ts.events[e + 1];
      while (next < pieces.size() && pieces[next].t0 <= e0) ts.active.push_back(next++);
      std::erase_if(ts.active, [&](size_t i) { return pieces[i].t1 <= e0; });
      if (ts.active.empty()) continue;
      ts.lights.push_back(integrateCovering(pieces, ts.active, e0, e1, ts));
      ts.lightEnds.push_back(e1);
    }
  }

  TransferFunction tf_;
  OpticalModel model_;
  Glow glow_;
  std::optional<Illumination> illumination_;
  std::vector<VolumeWalk> walks_;
  std::vector<SurfaceWalk> surfaces_;
  std::vector<IsoWalk> isosurfaces_;
};

void refuseWhatCannotBeIntegrated(const Spec& spec) {
  const std::string file = spec.source.string();
  if (spec.transfer_function.color_model != "rgb")
    throw InputError(file, "/transfer_function/color_model",
                     "the exact integrator needs \"rgb\" (colour must be linear between entries)");
  if (spec.transfer_function.points.empty())
    throw InputError(file, "/transfer_function/points", "at least one entry");
}

}  // namespace

ImageRGBA renderExact(const Spec& spec, const std::vector<Volume>& volumes, const ExactOptions& options,
                      ExactStats* stats) {
  return renderExact(spec, volumes, loadObjects(spec, volumes), options, stats);
}

ImageRGBA renderExact(const Spec& spec, const std::vector<Volume>& volumes, const SceneObjects& objects,
                      const ExactOptions& options, ExactStats* stats) {
  refuseWhatCannotBeIntegrated(spec);
  const auto start = std::chrono::steady_clock::now();
  const Camera camera(spec.view, spec.image);
  const RayIntegrator integrator(spec, volumes, objects, camera);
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
    integrator.prepare(ts);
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
