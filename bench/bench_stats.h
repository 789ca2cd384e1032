// What the benchmarks share: the median of repeated timings, the process's
// peak resident memory, and the --sizes list.
#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace vkvr::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

inline double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// "512,1024" -> {512, 1024}.
inline std::vector<int> parseSizes(const char* list) {
  std::vector<int> sizes;
  for (const char* p = list; *p;) {
    sizes.push_back(std::atoi(p));
    p = std::strchr(p, ',');
    if (!p) break;
    ++p;
  }
  return sizes;
}

}  // namespace vkvr::bench
