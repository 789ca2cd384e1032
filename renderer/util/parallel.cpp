#include "util/parallel.h"

#include <algorithm>
#include <thread>
#include <vector>

namespace vkvr {

void parallelRanges(uint32_t n, const std::function<void(uint32_t, uint32_t)>& f) {
  const uint32_t threads = std::max(1u, std::min(std::thread::hardware_concurrency(), n / 4096 + 1));
  std::vector<std::thread> pool;
  for (uint32_t i = 1; i < threads; ++i) pool.emplace_back(f, uint32_t(uint64_t(n) * i / threads), uint32_t(uint64_t(n) * (i + 1) / threads));
  f(0, uint32_t(uint64_t(n) / threads));
  for (auto& th : pool) th.join();
}

}  // namespace vkvr
