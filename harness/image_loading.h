// Loading the two images a comparison reads: EXR (float, via vkvr::readExr)
// or anything cv::imread reads unchanged (PNG/TIFF, 8 or 16 bit integers
// scaled to [0, 1]; float TIFF kept as is). Grey images become R = G = B;
// images without alpha get A = 1.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace vkvr::harness {

struct LoadedImage {
  std::filesystem::path file;
  std::vector<cv::Mat> planes;  // R, G, B, A, each CV_32F
  std::map<std::string, std::string> attributes;  // EXR string attributes (vkvr.spec, ...)
  cv::Size size() const { return planes.empty() ? cv::Size() : planes[0].size(); }
};

// Throws InputError naming the file when it is missing, unreadable, of an
// unsupported pixel type, or holds NaN/Inf values (with their count and the
// first one's position).
LoadedImage loadImage(const std::filesystem::path& file);

// Throws InputError naming the file if any R, G, B or A value is NaN or Inf.
void checkFinite(const LoadedImage& image);

}  // namespace vkvr::harness
