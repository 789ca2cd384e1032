#include "mesh/sample_type.h"

#include <limits>

namespace vkvr {
namespace {

template <typename T>
void loadAll(const uint8_t* p, size_t n, bool bigEndian, double* out) {
  for (size_t i = 0; i < n; ++i) out[i] = double(loadValue<T>(p + i * sizeof(T), bigEndian));
}

}  // namespace

size_t sampleSize(SampleType t) {
  switch (t) {
    case SampleType::Int8:
    case SampleType::UInt8: return 1;
    case SampleType::Int16:
    case SampleType::UInt16: return 2;
    case SampleType::Int32:
    case SampleType::UInt32:
    case SampleType::Float32: return 4;
    case SampleType::Int64:
    case SampleType::UInt64:
    case SampleType::Float64: return 8;
  }
  return 0;
}

const char* sampleTypeName(SampleType t) {
  switch (t) {
    case SampleType::Int8: return "int8";
    case SampleType::UInt8: return "uint8";
    case SampleType::Int16: return "int16";
    case SampleType::UInt16: return "uint16";
    case SampleType::Int32: return "int32";
    case SampleType::UInt32: return "uint32";
    case SampleType::Int64: return "int64";
    case SampleType::UInt64: return "uint64";
    case SampleType::Float32: return "float32";
    case SampleType::Float64: return "float64";
  }
  return "?";
}

bool isIntegral(SampleType t) { return t != SampleType::Float32 && t != SampleType::Float64; }

double sampleMin(SampleType t) {
  switch (t) {
    case SampleType::Int8: return std::numeric_limits<int8_t>::min();
    case SampleType::Int16: return std::numeric_limits<int16_t>::min();
    case SampleType::Int32: return std::numeric_limits<int32_t>::min();
    case SampleType::Int64: return double(std::numeric_limits<int64_t>::min());
    case SampleType::UInt8:
    case SampleType::UInt16:
    case SampleType::UInt32:
    case SampleType::UInt64: return 0;
    case SampleType::Float32:
    case SampleType::Float64: return -std::numeric_limits<double>::infinity();
  }
  return 0;
}

double sampleMax(SampleType t) {
  switch (t) {
    case SampleType::Int8: return std::numeric_limits<int8_t>::max();
    case SampleType::UInt8: return std::numeric_limits<uint8_t>::max();
    case SampleType::Int16: return std::numeric_limits<int16_t>::max();
    case SampleType::UInt16: return std::numeric_limits<uint16_t>::max();
    case SampleType::Int32: return std::numeric_limits<int32_t>::max();
    case SampleType::UInt32: return std::numeric_limits<uint32_t>::max();
    case SampleType::Int64: return double(std::numeric_limits<int64_t>::max());
    case SampleType::UInt64: return double(std::numeric_limits<uint64_t>::max());
    case SampleType::Float32:
    case SampleType::Float64: return std::numeric_limits<double>::infinity();
  }
  return 0;
}

void loadSamples(SampleType t, const uint8_t* p, size_t n, bool bigEndian, double* out) {
  switch (t) {
    case SampleType::Int8: return loadAll<int8_t>(p, n, bigEndian, out);
    case SampleType::UInt8: return loadAll<uint8_t>(p, n, bigEndian, out);
    case SampleType::Int16: return loadAll<int16_t>(p, n, bigEndian, out);
    case SampleType::UInt16: return loadAll<uint16_t>(p, n, bigEndian, out);
    case SampleType::Int32: return loadAll<int32_t>(p, n, bigEndian, out);
    case SampleType::UInt32: return loadAll<uint32_t>(p, n, bigEndian, out);
    case SampleType::Int64: return loadAll<int64_t>(p, n, bigEndian, out);
    case SampleType::UInt64: return loadAll<uint64_t>(p, n, bigEndian, out);
    case SampleType::Float32: return loadAll<float>(p, n, bigEndian, out);
    case SampleType::Float64: return loadAll<double>(p, n, bigEndian, out);
  }
}

}  // namespace vkvr
