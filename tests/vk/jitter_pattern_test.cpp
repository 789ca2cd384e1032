// The ray marcher's jitter tiles: blue noise (void-and-cluster) ranks every
// pixel once and keeps its low frequencies weak, white noise does not; both
// are deterministic and lie in [0, 1).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "vk/raymarch/approximations.h"
#include "vk/raymarch/jitter_pattern.h"

namespace vkvr::raymarch {
namespace {

// Blue noise (void-and-cluster) ranks every pixel once and keeps its low
// frequencies weak; white noise does not.
double lowFrequencyPower(const std::vector<float>& tile, int n) {
  double mean = 0;
  for (float v : tile) mean += v;
  mean /= tile.size();
  double power = 0;
  for (int fy = -n / 2; fy < n / 2; ++fy)
    for (int fx = -n / 2; fx < n / 2; ++fx) {
      if ((fx == 0 && fy == 0) || fx * fx + fy * fy > (n / 8) * (n / 8)) continue;
      double re = 0, im = 0;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const double phase = -2 * M_PI * (fx * x + fy * y) / n, v = tile[size_t(y * n + x)] - mean;
          re += v * std::cos(phase);
          im += v * std::sin(phase);
        }
      power += re * re + im * im;
    }
  return power;
}

TEST(JitterPattern, BlueNoiseRanksEveryPixelOnceWithWeakLowFrequencies) {
  const int n = 32;
  const std::vector<float> blue = jitterPattern(Jitter::Blue, n), white = jitterPattern(Jitter::White, n);
  std::vector<int> seen(size_t(n) * n, 0);
  for (float v : blue) {
    ASSERT_GT(v, 0.0f);
    ASSERT_LT(v, 1.0f);
    ++seen[size_t(v * n * n)];
  }
  for (int s : seen) EXPECT_EQ(s, 1);
  for (float v : white) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LT(v, 1.0f);
  }
  const double b = lowFrequencyPower(blue, n), w = lowFrequencyPower(white, n);
  std::printf("power below n/8 cycles: blue %.3g, white %.3g\n", b, w);
  EXPECT_LT(b, 0.1 * w);
  EXPECT_EQ(jitterPattern(Jitter::Blue, n), blue);  // deterministic
}

}  // namespace
}  // namespace vkvr::raymarch
