#include "optics/preintegration_table.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace vkvr {

PieceLight segmentLight(const TransferFunction& tf, OpticalModel model, Glow glow, double sFront, double sBack,
                        double length) {
  PieceLight total;
  if (!(length > 0)) return total;
  thread_local std::vector<double> fractions;
  thread_local std::vector<TransferFunction::LinearPiece> pieces;
  tf.linearPieces(sFront, sBack, fractions, pieces);
  for (const TransferFunction::LinearPiece& p : pieces) {  // front to back
    RayPiece piece;
    piece.length = length * (p.f1 - p.f0);
    piece.tauFront = p.ends.atLo.extinction;
    piece.tauBack = p.ends.atHi.extinction;
    piece.colorFront = p.ends.atLo.color;
    piece.colorBack = p.ends.atHi.color;
    const PieceLight light = integratePiece(piece, model, glow);
    total.emitted += total.transmittance * light.emitted;
    total.transmittance *= light.transmittance;
  }
  return total;
}

glm::dvec4 PreintegrationTable::lookup(double sFront, double sBack, double length) const {
  const double n1 = n - 1;
  const double g[3] = {std::clamp((sFront - sMin) / (sMax - sMin), 0.0, 1.0) * n1,
                       std::clamp((sBack - sMin) / (sMax - sMin), 0.0, 1.0) * n1,
                       std::clamp(length / lengthMax, 0.0, 1.0) * n1};
  int i[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    i[a] = std::min(int(std::floor(g[a])), n - 2);
    f[a] = g[a] - i[a];
  }
  glm::dvec4 r(0.0);
  for (int corner = 0; corner < 8; ++corner) {
    double w = 1.0;
    int at[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      at[a] = i[a] + bit;
      w *= bit ? f[a] : 1.0 - f[a];
    }
    r += w * glm::dvec4(entries[index(at[0], at[1], at[2])]);
  }
  return r;
}

std::vector<float> PreintegrationTable::packed() const {
  std::vector<float> out = {float(sMin), float(sMax), float(lengthMax), float(n)};
  out.reserve(4 + 4 * entries.size());
  for (const glm::vec4& e : entries) out.insert(out.end(), {e.r, e.g, e.b, e.a});
  return out;
}

PreintegrationTable buildPreintegrationTable(const TransferFunction& tf, OpticalModel model, Glow glow, double sMin,
                                             double sMax, double lengthMax, int n) {
  if (n < 2 || n > 128) throw std::invalid_argument("pre-integration table size must be in [2, 128]");
  PreintegrationTable t;
  t.n = n;
  t.sMin = sMin;
  t.sMax = sMax > sMin ? sMax : sMin + 1.0;
  t.lengthMax = lengthMax > 0 ? lengthMax : 1.0;
  t.entries.resize(size_t(n) * n * n);
  const double n1 = n - 1;
  auto fill = [&](int length) {
    const double len = t.lengthMax * (length / n1);
    for (int back = 0; back < n; ++back)
      for (int front = 0; front < n; ++front) {
        const double sf = t.sMin + (t.sMax - t.sMin) * (front / n1), sb = t.sMin + (t.sMax - t.sMin) * (back / n1);
        const PieceLight l = segmentLight(tf, model, glow, sf, sb, len);
        t.entries[t.index(front, back, length)] = glm::vec4(glm::vec3(l.emitted), float(l.transmittance));
      }
  };
  // Length slices are independent: one thread per share of them.
  const int threads = std::max(1, std::min(n, int(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int w = 0; w < threads; ++w)
    pool.emplace_back([&, w] {
      for (int k = w; k < n; k += threads) fill(k);
    });
  for (auto& th : pool) th.join();
  return t;
}

}  // namespace vkvr
