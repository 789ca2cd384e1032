// PLY 1.0 (Turk's polygon file format; triangle_mesh.h): the header names
// each element and its properties in file order, so every element is read
// (or read past) by the same loop, ascii or binary.
#include <cmath>
#include <string>
#include <vector>

#include "mesh/sample_type.h"
#include "mesh/scanner.h"
#include "mesh/surface_builder.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {
namespace {

struct PlyProperty {
  std::string name;
  SampleType type = SampleType::Float32;
  bool list = false;
  SampleType countType = SampleType::UInt8;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  size_t at = 0;  // where the header declared it
  std::vector<PlyProperty> properties;
};

SampleType plyType(const Scanner& s, std::string_view t, size_t at) {
  static const std::pair<const char*, SampleType> kTypes[] = {
      {"char", SampleType::Int8},     {"int8", SampleType::Int8},       {"uchar", SampleType::UInt8},
      {"uint8", SampleType::UInt8},   {"short", SampleType::Int16},     {"int16", SampleType::Int16},
      {"ushort", SampleType::UInt16}, {"uint16", SampleType::UInt16},   {"int", SampleType::Int32},
      {"int32", SampleType::Int32},   {"uint", SampleType::UInt32},     {"uint32", SampleType::UInt32},
      {"float", SampleType::Float32}, {"float32", SampleType::Float32}, {"double", SampleType::Float64},
      {"float64", SampleType::Float64}};
  for (const auto& [name, type] : kTypes)
    if (t == name) return type;
  s.failAtLine(at, "unknown PLY property type " + printable(t) +
                       " (expected char, uchar, short, ushort, int, uint, float, double or their sized names)");
}

// Reads one value of a property, ascii or binary.
class PlyValues {
 public:
  PlyValues(Scanner& s, int encoding) : s_(s), encoding_(encoding) {}
  double next(SampleType t, const char* what) {
    if (encoding_ == 0) {
      const size_t at = s_.pos();
      const std::string_view tok = s_.token(what);
      const double v = s_.numberIn(tok, at, what);
      if (isIntegral(t) && (v != std::floor(v) || v < sampleMin(t) || v > sampleMax(t)))
        s_.fail(at, std::string("expected ") + what + " of type " + sampleTypeName(t) + ", found " + printable(tok));
      return v;
    }
    const size_t n = sampleSize(t);
    const uint8_t* p = reinterpret_cast<const uint8_t*>(s_.bytes(n, what));
    double v;
    loadSamples(t, p, 1, encoding_ == 2, &v);
    return v;
  }

 private:
  Scanner& s_;
  int encoding_;  // 0 ascii, 1 binary little-endian, 2 binary big-endian
};

}  // namespace

TriangleMesh readPly(const std::filesystem::path& file) {
  Scanner s(file);
  SurfaceBuilder b(s);
  if (s.restOfLine() != "ply") s.fail(0, "expected the magic line 'ply'");
  int encoding = -1;
  std::vector<PlyElement> elements;
  for (;;) {
    if (s.remaining() == 0) s.fail(s.pos(), "unexpected end of file in the header; expected end_header");
    const size_t at = s.pos();
    const auto tok = s.lineTokens();
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() != 3 || tok[2] != "1.0") s.failAtLine(at, "expected 'format <encoding> 1.0'");
      if (tok[1] == "ascii") encoding = 0;
      else if (tok[1] == "binary_little_endian") encoding = 1;
      else if (tok[1] == "binary_big_endian") encoding = 2;
      else s.failAtLine(at, "unknown PLY format " + printable(tok[1]) +
                                "; expected ascii, binary_little_endian or binary_big_endian");
    } else if (tok[0] == "element") {
      if (tok.size() != 3) s.failAtLine(at, "expected 'element <name> <count>'");
      const int64_t n = s.integerIn(tok[2], at, "the element count");
      if (n < 0) s.failAtLine(at, "negative element count");
      elements.push_back({std::string(tok[1]), n, at, {}});
    } else if (tok[0] == "property") {
      if (elements.empty()) s.failAtLine(at, "a property before any element");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.list = true;
        p.countType = plyType(s, tok[2], at);
        p.type = plyType(s, tok[3], at);
        p.name = tok[4];
        if (!isIntegral(p.countType)) s.failAtLine(at, "a list's count must have an integer type");
      } else if (tok.size() == 3) {
        p.type = plyType(s, tok[1], at);
        p.name = tok[2];
      } else {
        s.failAtLine(at, "expected 'property <type> <name>' or 'property list <count type> <type> <name>'");
      }
      elements.back().properties.push_back(p);
    } else {
      s.failAtLine(at, "unknown header line " + printable(tok[0]));
    }
  }
  if (encoding < 0) s.fail(s.pos(), "the header has no 'format' line");
  if (encoding > 0) s.useByteOffsets();
  PlyValues values(s, encoding);
  bool vertices = false, faces = false;
  std::vector<int64_t> ids;
  for (const PlyElement& e : elements) {
    // Each value takes at least one byte (binary) or two characters (ascii).
    double smallest = 0;
    for (const PlyProperty& p : e.properties) smallest += p.list ? double(sampleSize(p.countType)) : double(sampleSize(p.type));
    if (encoding == 0) smallest = 2.0 * double(e.properties.size());
    if (double(e.count) * smallest > double(s.remaining()))
      s.failAtLine(e.at, "file too short for " + std::to_string(e.count) + " " + e.name + " elements");
    const bool isVertex = e.name == "vertex", isFace = e.name == "face";
    int xyz[3] = {-1, -1, -1}, nxyz[3] = {-1, -1, -1}, list = -1;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const PlyProperty& p = e.properties[k];
      for (int a = 0; a < 3; ++a) {
        if (p.name == std::string(1, char('x' + a))) xyz[a] = int(k);
        if (p.name == "n" + std::string(1, char('x' + a))) nxyz[a] = int(k);
      }
      if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) list = int(k);
    }
    if (isVertex) {
      vertices = true;
      for (int a = 0; a < 3; ++a)
        if (xyz[a] < 0 || e.properties[size_t(xyz[a])].list)
          s.failAtLine(e.at, std::string("element vertex has no scalar property ") + char('x' + a));
    }
    const bool normals = isVertex && nxyz[0] >= 0 && nxyz[1] >= 0 && nxyz[2] >= 0;
    if (isFace) {
      if (!vertices) s.failAtLine(e.at, "element face before element vertex");
      if (list < 0) s.failAtLine(e.at, "element face has no list property vertex_indices");
      faces = true;
    }
    std::vector<double> scalar(e.properties.size());
    for (int64_t i = 0; i < e.count; ++i) {
      const size_t at = s.pos();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (!p.list) {
          scalar[k] = values.next(p.type, "a property value");
          continue;
        }
        const double n = values.next(p.countType, "a list count");
        if (n < 0 || n > double(s.remaining())) s.fail(at, "list count " + std::to_string(int64_t(n)) + " out of range");
        const bool keep = isFace && int(k) == list;
        if (keep) ids.resize(size_t(n));
        for (int64_t j = 0; j < int64_t(n); ++j) {
          const double v = values.next(p.type, "a list value");
          if (keep) {
            if (!isIntegral(p.type)) s.fail(at, "vertex_indices must have an integer type");
            ids[size_t(j)] = int64_t(v);
          }
        }
      }
      if (isVertex) {
        b.addPoint({scalar[size_t(xyz[0])], scalar[size_t(xyz[1])], scalar[size_t(xyz[2])]}, at);
        if (normals) b.addNormal({scalar[size_t(nxyz[0])], scalar[size_t(nxyz[1])], scalar[size_t(nxyz[2])]});
      } else if (isFace) {
        b.addPolygon(ids.data(), b.normalCount() == b.pointCount() ? ids.data() : nullptr, ids.size(), at);
      }
    }
  }
  if (!vertices || !faces) s.fail(s.pos(), "expected elements vertex and face");
  if (!s.atEnd()) s.fail(s.pos(), "unexpected data after the last element (wrong counts?)");
  return b.finish();
}

}  // namespace vkvr
