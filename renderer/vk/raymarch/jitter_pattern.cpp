#include "vk/raymarch/jitter_pattern.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "vk/raymarch/approximations.h"

namespace vkvr::raymarch {
namespace {

// A 32-bit integer hash (Jarzynski & Olano 2020, PCG's output stage), so the
// pattern does not depend on a standard library's distributions.
uint32_t pcgHash(uint32_t v) {
  const uint32_t state = v * 747796405u + 2891336453u;
  const uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Void-and-cluster on an n x n torus with a Gaussian filter (sigma 1.5).
class VoidAndCluster {
 public:
  explicit VoidAndCluster(int n) : n_(n), ones_(size_t(n) * n, 0), energy_(size_t(n) * n, 0.0) {
    const int r = std::min(n / 2, 6);
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx)
        if (2 * std::abs(dx) < n + (n % 2) && 2 * std::abs(dy) < n + (n % 2))  // each torus offset once
          kernel_.push_back({dx, dy, std::exp(-(dx * dx + dy * dy) / (2.0 * 1.5 * 1.5))});
  }

  std::vector<float> ranks() {
    const int count = n_ * n_;
    // The initial pattern: a tenth of the pixels, then clusters moved into
    // voids until the tightest cluster is the largest void.
    const int initial = std::max(1, count / 10);
    for (uint32_t i = 0, placed = 0; placed < uint32_t(initial); ++i) {
      const int p = int(pcgHash(i) % uint32_t(count));
      if (!ones_[size_t(p)]) set(p, true), ++placed;
    }
    for (int guard = 0; guard < 4 * count; ++guard) {
      const int cluster = tightestCluster();
      set(cluster, false);
      const int gap = largestVoid();
      set(gap, true);
      if (gap == cluster) break;
    }
    const std::vector<uint8_t> prototype = ones_;
    const std::vector<double> prototypeEnergy = energy_;
    std::vector<int> rank(size_t(count), -1);
    // Phase 1: the initial ones ranked from the tightest cluster down.
    for (int r = initial - 1; r >= 0; --r) {
      const int cluster = tightestCluster();
      set(cluster, false);
      rank[size_t(cluster)] = r;
    }
    // Phases 2 and 3: from the initial pattern, the largest void filled next
    // (past half full the largest void of ones is the tightest cluster of
    // zeros, so one rule serves both phases).
    ones_ = prototype;
    energy_ = prototypeEnergy;
    for (int r = initial; r < count; ++r) {
      const int gap = largestVoid();
      set(gap, true);
      rank[size_t(gap)] = r;
    }
    std::vector<float> out(static_cast<size_t>(count));
    for (int p = 0; p < count; ++p) out[size_t(p)] = float((rank[size_t(p)] + 0.5) / count);
    return out;
  }

 private:
  struct Tap {
    int dx, dy;
    double weight;
  };
  void set(int p, bool one) {
    ones_[size_t(p)] = one;
    const int x = p % n_, y = p / n_;
    for (const Tap& t : kernel_) {
      const int q = ((y + t.dy + n_) % n_) * n_ + (x + t.dx + n_) % n_;
      energy_[size_t(q)] += one ? t.weight : -t.weight;
    }
  }
  int tightestCluster() const {  // the one with the most energy
    int best = -1;
    for (int p = 0; p < n_ * n_; ++p)
      if (ones_[size_t(p)] && (best < 0 || energy_[size_t(p)] > energy_[size_t(best)])) best = p;
    return best;
  }
  int largestVoid() const {  // the zero with the least energy
    int best = -1;
    for (int p = 0; p < n_ * n_; ++p)
      if (!ones_[size_t(p)] && (best < 0 || energy_[size_t(p)] < energy_[size_t(best)])) best = p;
    return best;
  }

  int n_;
  std::vector<uint8_t> ones_;
  std::vector<double> energy_;
  std::vector<Tap> kernel_;
};

}  // namespace

std::vector<float> jitterPattern(Jitter kind, int n) {
  if (n < 2 || n > 128) throw std::invalid_argument("jitter tile size must be in [2, 128]");
  if (kind == Jitter::Blue) return VoidAndCluster(n).ranks();
  std::vector<float> out(size_t(n) * n, 0.5f);
  if (kind == Jitter::White)
    for (size_t i = 0; i < out.size(); ++i) out[i] = float(((pcgHash(uint32_t(i) ^ 0x9e3779b9u) >> 9) + 0.5) / 8388608.0);  // exact in float, < 1
  return out;
}

}  // namespace vkvr::raymarch
