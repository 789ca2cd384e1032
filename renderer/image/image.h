// RGBA float images and their files. EXR (RGBA float32) is the comparison
// format; PNG is for previews only (clamped to [0, 1], never compared).
//
// Every EXR vkvr writes carries the resolved spec and the renderer settings in
// string header attributes (kSpecAttribute, kRendererAttribute).
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace vkvr {

inline constexpr const char* kSpecAttribute = "vkvr.spec";          // resolved spec JSON
inline constexpr const char* kRendererAttribute = "vkvr.renderer";  // method, approximations, device, version

struct ImageRGBA {
  int width = 0, height = 0;
  std::vector<float> rgba;  // row-major, row 0 = top row of the picture, 4 floats per pixel

  ImageRGBA() = default;
  ImageRGBA(int w, int h) : width(w), height(h), rgba(size_t(w) * size_t(h) * 4, 0.0f) {}
  float* at(int x, int y) { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
  const float* at(int x, int y) const { return &rgba[(size_t(y) * size_t(width) + size_t(x)) * 4]; }
};

struct ImageFile {
  ImageRGBA image;
  std::map<std::string, std::string> attributes;  // string header attributes
};

// Writes RGBA float32 EXR atomically (temporary name, then rename).
void writeExr(const std::filesystem::path& file, const ImageRGBA& image,
              const std::map<std::string, std::string>& attributes);

// Reads an EXR; missing A reads as 1, missing colour channels are an error.
// Throws InputError naming the file for unreadable or malformed input.
ImageFile readExr(const std::filesystem::path& file);

// 8-bit PNG preview, clamped, with A dropped (composited over nothing).
void writePngPreview(const std::filesystem::path& file, const ImageRGBA& image);

}  // namespace vkvr
