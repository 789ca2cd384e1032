// Constructed images shared by the harness tests.
#pragma once

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace vkvr::harness::testing {

inline std::filesystem::path tempDir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("vkvr_harness_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

// A volume-rendering-like benchmark channel: an elliptical non-background
// region on black with smooth gradients (a glow falling off from an
// off-centre core plus a ramp), values in about [0.15, 0.8].
inline cv::Mat smoothBenchmark(int w, int h, double phase = 0.0) {
  cv::Mat img = cv::Mat::zeros(h, w, CV_32F);
  const double cx = 0.5 * w, cy = 0.5 * h, rx = 0.42 * w, ry = 0.36 * h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double u = (x + 0.5 - cx) / rx, v = (y + 0.5 - cy) / ry, r2 = u * u + v * v;
      if (r2 >= 1) continue;
      const double core = std::exp(-4.0 * ((u - 0.3) * (u - 0.3) + (v + 0.2) * (v + 0.2)));
      img.at<float>(y, x) = float(0.15 + 0.45 * core + 0.2 * (1 - r2) * (0.5 + 0.5 * std::sin(3 * u + phase)));
    }
  return img;
}

inline cv::Mat fullMask(cv::Size s) { return cv::Mat(s, CV_8U, cv::Scalar(255)); }

}  // namespace vkvr::harness::testing
