// The scalar types that grid files store their samples in (VTK legacy and
// XML, NRRD, NIfTI-1, SLC), and their decoding to double in either byte
// order. One table for every reader, so that a type means the same bytes
// everywhere.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

namespace vkvr {

enum class SampleType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

// Bytes per sample.
size_t sampleSize(SampleType t);
// vkvr's name for it, as RegularGrid::sampleType and MeshField::sampleType
// spell it: "int8", "uint8", ..., "float32", "float64".
const char* sampleTypeName(SampleType t);
bool isIntegral(SampleType t);
// The range an integer type holds, as doubles (for checking text values);
// -inf and inf for the floating-point types.
double sampleMin(SampleType t);
double sampleMax(SampleType t);

// A value of type T stored at p in the given byte order (also for headers).
template <typename T>
T loadValue(const uint8_t* p, bool bigEndian) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, p, sizeof(T));
  if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

// n consecutive samples of type t from p, stored big- or little-endian, into
// out[0..n). 64-bit integers become the nearest double.
void loadSamples(SampleType t, const uint8_t* p, size_t n, bool bigEndian, double* out);

}  // namespace vkvr
