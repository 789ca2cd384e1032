// VTK XML files (.vtu, .vti, .vtr): the document parsed into elements and
// the DataArrays decoded, for every VTK XML reader.
//
// A small XML scanner (elements, attributes, text ranges; comments and the
// prolog skipped) is enough for VTK's own files and avoids a dependency.
// DataArrays may be format="ascii", "binary" (base64, with a UInt32/UInt64
// byte-count header, or with compressor="vtkZLibDataCompressor" the blocked
// header nblocks, blocksize, lastblocksize, compressed sizes) or "appended"
// (offset into <AppendedData encoding="raw|base64"> after its '_').
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh_field.h"
#include "mesh/sample_type.h"

namespace vkvr {

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  size_t offset = 0;                  // byte of its '<'
  size_t textBegin = 0, textEnd = 0;  // its character content (leaf elements)

  const std::string* attribute(const std::string& key) const;
  std::string attributeOr(const std::string& key, const std::string& fallback) const;
};

// The first child element named name, or nullptr.
const XmlElement* child(const XmlElement& e, const std::string& name);

// A structured extent "x0 x1 y0 y1 z0 z1" (inclusive sample indices).
struct Extent {
  std::array<int64_t, 6> bounds{0, -1, 0, -1, 0, -1};
  int64_t samples(int a) const { return bounds[size_t(2 * a + 1)] - bounds[size_t(2 * a)] + 1; }
  bool empty() const { return samples(0) <= 0 || samples(1) <= 0 || samples(2) <= 0; }
  bool contains(const Extent& e) const;
  std::string text() const;  // "x0 x1 y0 y1 z0 z1"
};

class VtkXmlFile {
 public:
  // Reads and parses the file; InputError unless its root is <VTKFile
  // type="TYPE"> with a supported byte order, header type and compressor,
  // and it has the <TYPE> dataset element.
  VtkXmlFile(const std::filesystem::path& file, const std::string& type);

  const std::string& path() const { return path_; }
  // The dataset element (<UnstructuredGrid>, <ImageData>, ...).
  const XmlElement& dataset() const { return *dataset_; }

  // "<Name> at byte N" (a DataArray: with its Name attribute), for messages.
  std::string describe(const XmlElement& e) const;
  [[noreturn]] void fail(const XmlElement& e, const std::string& what) const;

  // A non-negative integer attribute (below 2^31); InputError if missing or not one.
  int64_t countAttribute(const XmlElement& e, const char* key) const;
  // n numbers of a whitespace-separated attribute ("Origin", "WholeExtent", ...);
  // the fallback when it is absent and a fallback is given.
  std::vector<double> numbersAttribute(const XmlElement& e, const char* key, size_t n,
                                       const std::vector<double>* fallback = nullptr) const;

  // An extent attribute (WholeExtent, Extent): six integers, each axis's
  // upper index at least its lower one minus one (an empty piece).
  Extent extentAttribute(const XmlElement& e, const char* key) const;
  // The dataset's WholeExtent, refused where it claims more samples than the
  // file can hold values for (a byte each, compressed at most 1032:1), so
  // that nothing is allocated for an absurd claim.
  Extent wholeExtent() const;
  // The <Piece> children of the dataset whose Extent is not empty, each
  // checked to lie within whole.
  std::vector<std::pair<const XmlElement*, Extent>> pieces(const Extent& whole) const;
  // The point and cell data of structured pieces (ImageData,
  // RectilinearGrid) gathered over the whole extent: sample (i, j, k) of the
  // whole extent at index i + nx (j + ny k), cells likewise. Every piece must
  // hold the same arrays, and the pieces together every sample and cell.
  std::vector<MeshField> structuredFields(const Extent& whole) const;

  // A DataArray's NumberOfComponents (1 to 64) and stored type.
  int components(const XmlElement& da) const;
  SampleType type(const XmlElement& da) const;
  // Its values as doubles: exactly `expected` of them, or any number if expected < 0.
  std::vector<double> values(const XmlElement& da, int64_t expected) const;

 private:
  class Payload;
  std::vector<double> decodeBinary(Payload& payload, SampleType type, int64_t expected,
                                   const std::string& where) const;
  uint64_t headerValue(const uint8_t* p) const;

  std::string path_, doc_;
  XmlElement root_;
  const XmlElement* dataset_ = nullptr;
  bool bigEndian_ = false;
  size_t headerSize_ = 4;  // UInt32 or UInt64
  bool zlib_ = false;
  const XmlElement* appended_ = nullptr;
  bool appendedBase64_ = false;
};

}  // namespace vkvr
