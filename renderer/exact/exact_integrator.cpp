#include "exact/exact_integrator.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include "exact/progress.h"
#include "exact/ray_walk.h"
#include "optics/optics.h"
#include "transfer/transfer_function.h"
#include "util/error.h"

namespace vkvr {
namespace {

// A piece of ray on which tau and colour are linear (one grid's segment
// between transfer-function breakpoints); front = smaller t.
struct Piece {
  double t0, t1;
  double tau0, tau1;
  glm::dvec3 c0, c1;
};

struct ThreadState {
  std::vector<RayWalker::Scratch> scratch;  // per volume
  std::vector<TetSegment> segments;
  std::vector<Piece> pieces;
  std::vector<double> fractions, events;
  std::vector<TransferFunction::LinearPiece> linear;
  std::vector<size_t> active;
  std::vector<PieceLight> lights;
  RayWalker::Counters counters;
  int64_t pieceCount = 0;
};

class RayIntegrator {
 public:
  RayIntegrator(const Spec& spec, const std::vector<Volume>& volumes, const Camera& camera)
      : tf_(spec.transfer_function), model_(spec.optical_model.model), glow_(spec.optical_model.glow) {
    walkers_.reserve(volumes.size());
    for (const Volume& v : volumes) walkers_.emplace_back(v, camera);
  }

  size_t volumeCount() const { return walkers_.size(); }

  // Intensity reaching the eye along the ray (background included) and the
  // total transmittance.
  void trace(const Ray& ray, double px, double py, const glm::dvec3& background, ThreadState& ts,
             glm::dvec3& intensity, double& transmittance) const {
    ts.pieces.clear();
    for (size_t v = 0; v < walkers_.size(); ++v) {
      ts.segments.clear();
      walkers_[v].segments(ray, px, py, ts.scratch[v], ts.segments, ts.counters);
      for (const TetSegment& s : ts.segments) appendPieces(s, ray.tMin, ray.tMax, ts);
    }
    ts.pieceCount += int64_t(ts.pieces.size());
    integrateUnion(ts);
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
        ts.pieces.push_back({ta, tb, p.ends.atLo.extinction, p.ends.atHi.extinction, p.ends.atLo.color,
                             p.ends.atHi.color});
    }
  }

  // The union of all pieces, front to back: on each interval between
  // consecutive piece ends, extinction and glow of the pieces covering it add.
  void integrateUnion(ThreadState& ts) const {
    auto& pieces = ts.pieces;
    ts.lights.clear();
    // One volume's walks give pieces in depth order that touch end to end:
    // each is then an interval of its own, integrated directly (the same
    // numbers the general sweep below would add up, without its sorting).
    bool disjoint = true;
    for (size_t i = 1; i < pieces.size() && disjoint; ++i) disjoint = pieces[i].t0 >= pieces[i - 1].t1;
    if (disjoint) {
      for (const Piece& p : pieces) {
        RayPiece rp;
        rp.length = p.t1 - p.t0;
        rp.tauFront = p.tau0;
        rp.tauBack = p.tau1;
        rp.colorFront = p.c0;
        rp.colorBack = p.c1;
        ts.lights.push_back(integrateGlowPiece(glowPieceOf(rp, glow_), model_));
      }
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
      GlowPiece sum;
      sum.length = e1 - e0;
      for (size_t i : ts.active) {
        const Piece& p = pieces[i];
        // Exact at the piece's own ends (the common, non-overlapping case).
        auto at = [&](double t, double v0, double v1) {
          return t == p.t0 ? v0 : t == p.t1 ? v1 : v0 + (v1 - v0) * ((t - p.t0) / (p.t1 - p.t0));
        };
        auto atc = [&](double t, const glm::dvec3& v0, const glm::dvec3& v1) {
          return t == p.t0 ? v0 : t == p.t1 ? v1 : v0 + (v1 - v0) * ((t - p.t0) / (p.t1 - p.t0));
        };
        RayPiece rp;
        rp.length = sum.length;
        rp.tauFront = at(e0, p.tau0, p.tau1);
        rp.tauBack = at(e1, p.tau0, p.tau1);
        rp.colorFront = atc(e0, p.c0, p.c1);
        rp.colorBack = atc(e1, p.c0, p.c1);
        const GlowPiece g = glowPieceOf(rp, glow_);
        sum.tauFront += g.tauFront;
        sum.tauBack += g.tauBack;
        for (int k = 0; k < 3; ++k) sum.glowBernstein[k] += g.glowBernstein[k];
      }
      ts.lights.push_back(integrateGlowPiece(sum, model_));
    }
  }

  TransferFunction tf_;
  OpticalModel model_;
  Glow glow_;
  std::vector<RayWalker> walkers_;
};

void refuseWhatCannotBeIntegrated(const Spec& spec, const std::vector<Volume>& volumes) {
  const std::string file = spec.source.string();
  for (const Volume& v : volumes)
    if (v.trilinear())
      throw InputError(file, "/dataset/grids", "trilinear cells are not integrated yet");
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
  refuseWhatCannotBeIntegrated(spec, volumes);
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
    }
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return image;
}

}  // namespace vkvr
