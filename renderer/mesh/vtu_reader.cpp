// VTK XML UnstructuredGrid (.vtu) reader.
//
// A small XML scanner (elements, attributes, text ranges; comments and the
// prolog skipped) is enough for VTK's own files and avoids a dependency.
// DataArrays may be format="ascii", "binary" (base64, with a UInt32/UInt64
// byte-count header, or with compressor="vtkZLibDataCompressor" the blocked
// header nblocks, blocksize, lastblocksize, compressed sizes) or "appended"
// (offset into <AppendedData encoding="raw|base64"> after its '_').
//
// Base64 is decoded group by group, a padded group ending only that group:
// VTK encodes a binary header and its data as separate base64 streams, other
// writers as one; both decode to header || data this way.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include <zlib.h>

#include "mesh/readers.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

std::string byteAt(size_t offset) { return "byte " + std::to_string(offset); }

struct XmlElement {
  std::string name;
  std::vector<std::pair<std::string, std::string>> attributes;
  std::vector<XmlElement> children;
  size_t offset = 0;                   // byte of its '<'
  size_t textBegin = 0, textEnd = 0;   // its character content (leaf elements)

  const std::string* attribute(const std::string& key) const {
    for (const auto& [k, v] : attributes)
      if (k == key) return &v;
    return nullptr;
  }
  std::string attributeOr(const std::string& key, const std::string& fallback) const {
    const std::string* v = attribute(key);
    return v ? *v : fallback;
  }
};

class XmlScanner {
 public:
  XmlScanner(const std::string& doc, std::string file) : doc_(doc), file_(std::move(file)) {}

  XmlElement parseDocument() {
    skipMisc();
    if (!startsWith("<")) error(pos_, "expected the <VTKFile> element");
    XmlElement root = parseElement(0);
    return root;
  }

  [[noreturn]] void error(size_t at, const std::string& what) const { throw InputError(file_, byteAt(at), what); }

 private:
  bool startsWith(const char* s) const { return doc_.compare(pos_, std::strlen(s), s) == 0; }
  void skipSpace() {
    while (pos_ < doc_.size() && std::isspace(static_cast<unsigned char>(doc_[pos_]))) ++pos_;
  }
  void skipPast(const char* terminator, const char* what) {
    const size_t at = pos_;
    const size_t end = doc_.find(terminator, pos_);
    if (end == std::string::npos) error(at, std::string("unterminated ") + what);
    pos_ = end + std::strlen(terminator);
  }
  // Prolog, comments, doctype and whitespace between elements.
  void skipMisc() {
    for (;;) {
      skipSpace();
      if (startsWith("<?")) skipPast("?>", "processing instruction");
      else if (startsWith("<!--")) skipPast("-->", "comment");
      else if (startsWith("<!DOCTYPE")) skipPast(">", "doctype");
      else return;
    }
  }
  std::string parseName() {
    const size_t start = pos_;
    while (pos_ < doc_.size() && (std::isalnum(static_cast<unsigned char>(doc_[pos_])) || doc_[pos_] == '_' ||
                                  doc_[pos_] == ':' || doc_[pos_] == '-' || doc_[pos_] == '.'))
      ++pos_;
    if (pos_ == start) error(start, "expected an XML name");
    return doc_.substr(start, pos_ - start);
  }
  std::string decodeEntities(const std::string& s, size_t at) const {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] != '&') {
        out += s[i];
        continue;
      }
      const size_t semi = s.find(';', i);
      if (semi == std::string::npos) error(at, "unterminated character reference in an attribute");
      const std::string ent = s.substr(i + 1, semi - i - 1);
      if (ent == "lt") out += '<';
      else if (ent == "gt") out += '>';
      else if (ent == "amp") out += '&';
      else if (ent == "quot") out += '"';
      else if (ent == "apos") out += '\'';
      else error(at, "unsupported character reference &" + ent + ";");
      i = semi;
    }
    return out;
  }

  // Start tag at pos_ ('<'); returns with pos_ after the element.
  XmlElement parseElement(int depth) {
    if (depth > 32) error(pos_, "XML nested too deeply");
    XmlElement e;
    e.offset = pos_;
    ++pos_;
    e.name = parseName();
    for (;;) {
      skipSpace();
      if (pos_ >= doc_.size()) error(e.offset, "unterminated start tag <" + e.name + ">");
      if (startsWith("/>")) {
        pos_ += 2;
        e.textBegin = e.textEnd = pos_;
        return e;
      }
      if (doc_[pos_] == '>') {
        ++pos_;
        break;
      }
      const size_t attrAt = pos_;
      std::string key = parseName();
      skipSpace();
      if (pos_ >= doc_.size() || doc_[pos_] != '=') error(attrAt, "expected '=' after attribute " + key);
      ++pos_;
      skipSpace();
      if (pos_ >= doc_.size() || (doc_[pos_] != '"' && doc_[pos_] != '\''))
        error(pos_, "expected a quoted value for attribute " + key);
      const char quote = doc_[pos_++];
      const size_t end = doc_.find(quote, pos_);
      if (end == std::string::npos) error(attrAt, "unterminated value of attribute " + key);
      e.attributes.emplace_back(std::move(key), decodeEntities(doc_.substr(pos_, end - pos_), attrAt));
      pos_ = end + 1;
    }
    if (e.name == "AppendedData") return parseAppendedData(std::move(e));
    e.textBegin = pos_;
    for (;;) {
      const size_t lt = doc_.find('<', pos_);
      if (lt == std::string::npos) error(e.offset, "element <" + e.name + "> is not closed");
      if (e.children.empty()) e.textEnd = lt;
      pos_ = lt;
      if (startsWith("</")) {
        pos_ += 2;
        const size_t at = pos_;
        if (parseName() != e.name) error(at, "closing tag does not match <" + e.name + "> at " + byteAt(e.offset));
        skipSpace();
        if (pos_ >= doc_.size() || doc_[pos_] != '>') error(at, "expected '>'");
        ++pos_;
        return e;
      }
      if (startsWith("<!--")) skipPast("-->", "comment");
      else if (startsWith("<![CDATA[")) skipPast("]]>", "CDATA section");
      else e.children.push_back(parseElement(depth + 1));
    }
  }

  // Raw appended data may hold any byte, '<' included: it runs from after the
  // '_' to the last </AppendedData> (or the end of a truncated file, in which
  // case arrays reaching past it fail when read).
  XmlElement parseAppendedData(XmlElement e) {
    const size_t underscore = doc_.find('_', pos_);
    if (underscore == std::string::npos) error(e.offset, "<AppendedData> has no '_' before its data");
    for (size_t i = pos_; i < underscore; ++i)
      if (!std::isspace(static_cast<unsigned char>(doc_[i]))) error(i, "expected '_' to start the appended data");
    e.textBegin = underscore + 1;
    const size_t close = doc_.rfind("</AppendedData>");
    const bool closed = close != std::string::npos && close >= e.textBegin;
    e.textEnd = closed ? close : doc_.size();
    pos_ = closed ? close + std::strlen("</AppendedData>") : doc_.size();
    return e;
  }

  const std::string& doc_;
  std::string file_;
  size_t pos_ = 0;
};

// The decoded bytes of one binary DataArray payload, decoded only as far as
// asked (so a header can bound what follows before anything is allocated).
class Payload {
 public:
  Payload(const std::string& doc, size_t begin, size_t end, bool base64, std::string file, std::string what)
      : doc_(doc), begin_(begin), end_(end), pos_(begin), base64_(base64), file_(std::move(file)),
        what_(std::move(what)) {}

  // Upper bound on the decoded size still possible.
  size_t capacity() const { return base64_ ? buf_.size() + (end_ - pos_) / 4 * 3 + 3 : end_ - begin_; }

  // The first n decoded bytes; InputError if the payload is shorter.
  const uint8_t* first(size_t n, const std::string& needed) {
    if (!base64_) {
      if (n > end_ - begin_)
        throw InputError(file_, byteAt(end_), what_ + ": data ends after " + std::to_string(end_ - begin_) +
                                                  " bytes but " + needed + " needs " + std::to_string(n));
      return reinterpret_cast<const uint8_t*>(doc_.data() + begin_);
    }
    while (buf_.size() < n && decodeGroup()) {
    }
    if (buf_.size() < n)
      throw InputError(file_, byteAt(pos_), what_ + ": base64 data ends after " + std::to_string(buf_.size()) +
                                                " bytes but " + needed + " needs " + std::to_string(n));
    return buf_.data();
  }

 private:
  static int sextet(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
  }
  // Decodes one 4-character group; false at the end of the text.
  bool decodeGroup() {
    char group[4];
    size_t at[4];
    int got = 0;
    while (got < 4 && pos_ < end_) {
      const char c = doc_[pos_];
      if (!std::isspace(static_cast<unsigned char>(c))) {
        at[got] = pos_;
        group[got++] = c;
      }
      ++pos_;
    }
    if (got == 0) return false;
    if (got < 4) throw InputError(file_, byteAt(at[got - 1]), what_ + ": truncated base64 (incomplete 4-character group)");
    int pad = 0;
    uint32_t bits = 0;
    for (int k = 0; k < 4; ++k) {
      int s = 0;
      if (group[k] == '=' && k >= 2) ++pad;
      else if (pad > 0 || (s = sextet(group[k])) < 0)
        throw InputError(file_, byteAt(at[k]), what_ + ": invalid base64 character '" + std::string(1, group[k]) + "'");
      bits = (bits << 6) | uint32_t(s);
    }
    buf_.push_back(uint8_t(bits >> 16));
    if (pad < 2) buf_.push_back(uint8_t(bits >> 8));
    if (pad < 1) buf_.push_back(uint8_t(bits));
    return true;
  }

  const std::string& doc_;
  size_t begin_, end_, pos_;
  bool base64_;
  std::string file_, what_;
  std::vector<uint8_t> buf_;
};

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

struct ScalarType {
  const char* name;
  Scalar scalar;
  size_t size;
};
constexpr ScalarType kScalarTypes[] = {
    {"Int8", Scalar::Int8, 1},       {"UInt8", Scalar::UInt8, 1},     {"Int16", Scalar::Int16, 2},
    {"UInt16", Scalar::UInt16, 2},   {"Int32", Scalar::Int32, 4},     {"UInt32", Scalar::UInt32, 4},
    {"Int64", Scalar::Int64, 8},     {"UInt64", Scalar::UInt64, 8},   {"Float32", Scalar::Float32, 4},
    {"Float64", Scalar::Float64, 8},
};

template <typename T>
T load(const uint8_t* p, bool bigEndian) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, p, sizeof(T));
  if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

double loadScalar(Scalar s, const uint8_t* p, bool big) {
  switch (s) {
    case Scalar::Int8: return load<int8_t>(p, big);
    case Scalar::UInt8: return load<uint8_t>(p, big);
    case Scalar::Int16: return load<int16_t>(p, big);
    case Scalar::UInt16: return load<uint16_t>(p, big);
    case Scalar::Int32: return load<int32_t>(p, big);
    case Scalar::UInt32: return load<uint32_t>(p, big);
    case Scalar::Int64: return double(load<int64_t>(p, big));
    case Scalar::UInt64: return double(load<uint64_t>(p, big));
    case Scalar::Float32: return load<float>(p, big);
    case Scalar::Float64: return load<double>(p, big);
  }
  return 0;
}

struct VtuFile {
  std::string path;
  const std::string& doc;
  bool bigEndian = false;
  size_t headerSize = 4;  // UInt32 or UInt64
  bool zlib = false;
  const XmlElement* appended = nullptr;
  bool appendedBase64 = false;

  uint64_t headerValue(const uint8_t* p) const {
    return headerSize == 4 ? load<uint32_t>(p, bigEndian) : load<uint64_t>(p, bigEndian);
  }

  std::string describe(const XmlElement& da) const {
    return "<DataArray Name=\"" + da.attributeOr("Name", "") + "\"> at " + byteAt(da.offset);
  }

  int components(const XmlElement& da) const {
    const std::string s = da.attributeOr("NumberOfComponents", "1");
    int c = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), c);
    if (ec != std::errc() || end != s.data() + s.size() || c < 1 || c > 64)
      throw InputError(path, describe(da), "NumberOfComponents must be a positive integer, got '" + s + "'");
    return c;
  }

  // The values of a DataArray as doubles; `expected` values (or any count if < 0).
  std::vector<double> values(const XmlElement& da, int64_t expected) const {
    const std::string where = describe(da);
    const std::string typeName = da.attributeOr("type", "");
    const ScalarType* type = nullptr;
    for (const ScalarType& t : kScalarTypes)
      if (typeName == t.name) type = &t;
    if (type == nullptr) throw InputError(path, where, "unsupported type '" + typeName + "'");
    const std::string format = da.attributeOr("format", "ascii");
    std::vector<double> out;
    if (format == "ascii") {
      const char* p = doc.data() + da.textBegin;
      const char* end = doc.data() + da.textEnd;
      for (;;) {
        while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
        if (p >= end) break;
        double v = 0;
        const auto [next, ec] = std::from_chars(p, end, v);
        if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next)))) {
          const char* tokEnd = p;
          while (tokEnd < end && !std::isspace(static_cast<unsigned char>(*tokEnd))) ++tokEnd;
          throw InputError(path, byteAt(size_t(p - doc.data())),
                           where + ": expected a number, got '" + std::string(p, std::min<size_t>(tokEnd - p, 32)) + "'");
        }
        out.push_back(v);
        if (expected >= 0 && int64_t(out.size()) > expected) break;
        p = next;
      }
    } else if (format == "binary") {
      Payload payload(doc, da.textBegin, da.textEnd, true, path, where);
      out = decodeBinary(payload, *type, expected, where);
    } else if (format == "appended") {
      if (appended == nullptr) throw InputError(path, where, "format=\"appended\" but the file has no <AppendedData>");
      const std::string offText = da.attributeOr("offset", "");
      uint64_t offset = 0;
      const auto [end, ec] = std::from_chars(offText.data(), offText.data() + offText.size(), offset);
      if (ec != std::errc() || end != offText.data() + offText.size())
        throw InputError(path, where, "appended DataArray needs a non-negative integer offset, got '" + offText + "'");
      const size_t length = appended->textEnd - appended->textBegin;
      if (offset >= length)
        throw InputError(path, where, "appended offset " + offText + " is past the end of the appended data (" +
                                          std::to_string(length) + " bytes)");
      Payload payload(doc, appended->textBegin + offset, appended->textEnd, appendedBase64, path, where);
      out = decodeBinary(payload, *type, expected, where);
    } else {
      throw InputError(path, where, "unsupported format '" + format + "' (expected ascii, binary or appended)");
    }
    if (expected >= 0 && int64_t(out.size()) != expected)
      throw InputError(path, where, "expected " + std::to_string(expected) + " values, found " +
                                        (int64_t(out.size()) > expected ? "more" : std::to_string(out.size())));
    return out;
  }

  std::vector<double> decodeBinary(Payload& payload, const ScalarType& type, int64_t expected,
                                   const std::string& where) const {
    const size_t hs = headerSize;
    std::vector<uint8_t> inflated;
    const uint8_t* data = nullptr;
    uint64_t nbytes = 0;
    if (!zlib) {
      nbytes = headerValue(payload.first(hs, "the byte-count header"));
      if (nbytes > payload.capacity())
        throw InputError(path, where, "header says " + std::to_string(nbytes) + " bytes but only " +
                                          std::to_string(payload.capacity()) + " can follow");
      data = payload.first(hs + nbytes, "the array data") + hs;
    } else {
      const uint64_t nblocks = headerValue(payload.first(hs, "the compression header"));
      if (nblocks > payload.capacity() / hs)
        throw InputError(path, where, "compression header claims " + std::to_string(nblocks) +
                                          " blocks, more than the data can hold");
      const size_t headerBytes = hs * (3 + size_t(nblocks));
      const uint8_t* h = payload.first(headerBytes, "the compression header");
      const uint64_t blockSize = headerValue(h + hs);
      const uint64_t lastSize = headerValue(h + 2 * hs);
      uint64_t compressedTotal = 0;
      for (uint64_t b = 0; b < nblocks; ++b) {
        const uint64_t csize = headerValue(h + (3 + b) * hs);
        if (csize > payload.capacity() - compressedTotal)
          throw InputError(path, where, "compressed block " + std::to_string(b) + " claims " + std::to_string(csize) +
                                            " bytes, more than the data can hold");
        compressedTotal += csize;
      }
      // zlib cannot expand more than ~1032:1; refuse absurd sizes before allocating.
      const uint64_t bound = 1032 * compressedTotal + 1024;
      // (VTK writes its block size, 32768, even for one short block.)
      if ((nblocks > 1 && blockSize > bound) || lastSize > blockSize)
        throw InputError(path, where, "compression header inconsistent (block size " + std::to_string(blockSize) +
                                          ", last block " + std::to_string(lastSize) + ", compressed total " +
                                          std::to_string(compressedTotal) + ")");
      nbytes = nblocks == 0 ? 0 : (nblocks - 1) * blockSize + (lastSize != 0 ? lastSize : blockSize);
      if ((expected >= 0 && nbytes != uint64_t(expected) * type.size) || nbytes > bound)
        throw InputError(path, where, "compression header gives " + std::to_string(nbytes) + " bytes, expected " +
                                          (expected >= 0 ? std::to_string(uint64_t(expected) * type.size)
                                                         : "at most " + std::to_string(bound)));
      // Decoding further may move the buffer: take the header again from here.
      h = payload.first(headerBytes + compressedTotal, "the compressed blocks");
      const uint8_t* blocks = h + headerBytes;
      inflated.resize(nbytes);
      uint64_t in = 0;
      for (uint64_t b = 0; b < nblocks; ++b) {
        const uint64_t csize = headerValue(h + (3 + b) * hs);
        const uint64_t usize = b + 1 == nblocks && lastSize != 0 ? lastSize : blockSize;
        uLongf got = uLongf(usize);
        const int rc = uncompress(inflated.data() + b * blockSize, &got, blocks + in, uLong(csize));
        if (rc != Z_OK || got != usize)
          throw InputError(path, where, "zlib block " + std::to_string(b) + " of " + std::to_string(nblocks) +
                                            " is corrupt (" + (rc == Z_OK ? "wrong size" : zError(rc)) + ")");
        in += csize;
      }
      data = inflated.data();
    }
    if (nbytes % type.size != 0)
      throw InputError(path, where, std::to_string(nbytes) + " bytes is not a whole number of " + type.name + " values");
    if (expected >= 0 && nbytes != uint64_t(expected) * type.size)
      throw InputError(path, where, "expected " + std::to_string(expected) + " values (" +
                                        std::to_string(uint64_t(expected) * type.size) + " bytes), header says " +
                                        std::to_string(nbytes) + " bytes");
    std::vector<double> out(nbytes / type.size);
    for (size_t i = 0; i < out.size(); ++i) out[i] = loadScalar(type.scalar, data + i * type.size, bigEndian);
    return out;
  }
};

const XmlElement* child(const XmlElement& e, const std::string& name) {
  for (const XmlElement& c : e.children)
    if (c.name == name) return &c;
  return nullptr;
}

int64_t countAttribute(const std::string& path, const XmlElement& e, const char* key) {
  const std::string* s = e.attribute(key);
  if (s == nullptr) throw InputError(path, "<" + e.name + "> at " + byteAt(e.offset), std::string("missing ") + key);
  int64_t v = -1;
  const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec != std::errc() || end != s->data() + s->size() || v < 0 || v > int64_t(1) << 31)
    throw InputError(path, "<" + e.name + "> at " + byteAt(e.offset),
                     std::string(key) + " must be a non-negative integer below 2^31, got '" + *s + "'");
  return v;
}

// VTK's linear cell types below 3-D: read, counted and skipped.
struct FlatCell {
  int vtkType;
  const char* name;
  int vertices;  // -1: any number
};
constexpr FlatCell kFlatCells[] = {
    {1, "vertex", 1},    {2, "poly_vertex", -1}, {3, "line", 2},    {4, "poly_line", -1}, {5, "triangle", 3},
    {6, "triangle_strip", -1}, {7, "polygon", -1}, {8, "pixel", 4}, {9, "quad", 4},
};

}  // namespace

TetMesh readVtu(const std::filesystem::path& file) {
  const std::string path = file.string();
  std::string doc;
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(path, "", "cannot open file");
    doc.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  XmlScanner scanner(doc, path);
  const XmlElement root = scanner.parseDocument();
  if (root.name != "VTKFile") scanner.error(root.offset, "expected <VTKFile>, found <" + root.name + ">");
  const std::string type = root.attributeOr("type", "");
  if (type != "UnstructuredGrid")
    scanner.error(root.offset, "only VTKFile type=\"UnstructuredGrid\" is supported, got \"" + type + "\"");

  VtuFile vtu{path, doc};
  const std::string order = root.attributeOr("byte_order", "LittleEndian");
  if (order != "LittleEndian" && order != "BigEndian")
    scanner.error(root.offset, "byte_order must be LittleEndian or BigEndian, got \"" + order + "\"");
  vtu.bigEndian = order == "BigEndian";
  const std::string headerType = root.attributeOr("header_type", "UInt32");
  if (headerType != "UInt32" && headerType != "UInt64")
    scanner.error(root.offset, "header_type must be UInt32 or UInt64, got \"" + headerType + "\"");
  vtu.headerSize = headerType == "UInt32" ? 4 : 8;
  const std::string compressor = root.attributeOr("compressor", "");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    scanner.error(root.offset, "unsupported compressor \"" + compressor + "\" (only vtkZLibDataCompressor)");
  vtu.zlib = !compressor.empty();
  vtu.appended = child(root, "AppendedData");
  if (vtu.appended) {
    const std::string encoding = vtu.appended->attributeOr("encoding", "raw");
    if (encoding != "raw" && encoding != "base64")
      scanner.error(vtu.appended->offset, "AppendedData encoding must be raw or base64, got \"" + encoding + "\"");
    vtu.appendedBase64 = encoding == "base64";
  }

  const XmlElement* grid = child(root, "UnstructuredGrid");
  if (grid == nullptr) scanner.error(root.offset, "missing <UnstructuredGrid>");

  TetMesh mesh;
  MeshDiagnostics& diag = mesh.diagnostics;
  int pieceIndex = -1;
  for (const XmlElement& piece : grid->children) {
    if (piece.name != "Piece") continue;
    ++pieceIndex;
    const int64_t npts = countAttribute(path, piece, "NumberOfPoints");
    const int64_t ncells = countAttribute(path, piece, "NumberOfCells");
    const auto base = int32_t(mesh.points.size());
    if (int64_t(base) + npts > int64_t(INT32_MAX)) throw InputError(path, byteAt(piece.offset), "too many points");

    const XmlElement* pointsEl = child(piece, "Points");
    const XmlElement* pointsArray = pointsEl ? child(*pointsEl, "DataArray") : nullptr;
    if (pointsArray == nullptr && npts > 0) scanner.error(piece.offset, "<Piece> has no <Points><DataArray>");
    if (pointsArray) {
      if (vtu.components(*pointsArray) != 3)
        throw InputError(path, vtu.describe(*pointsArray), "Points must have NumberOfComponents=\"3\"");
      const std::vector<double> xyz = vtu.values(*pointsArray, 3 * npts);
      for (int64_t i = 0; i < npts; ++i) {
        const glm::dvec3 p{xyz[size_t(3 * i)], xyz[size_t(3 * i + 1)], xyz[size_t(3 * i + 2)]};
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          throw InputError(path, vtu.describe(*pointsArray), "non-finite coordinate at point " + std::to_string(i));
        mesh.points.push_back(p);
      }
    }

    // Cells.
    const XmlElement* cellsEl = child(piece, "Cells");
    if (cellsEl == nullptr && ncells > 0) scanner.error(piece.offset, "<Piece> has no <Cells>");
    std::vector<double> connectivity, offsets, types;
    if (cellsEl) {
      const XmlElement *conn = nullptr, *offs = nullptr, *typs = nullptr;
      for (const XmlElement& da : cellsEl->children) {
        const std::string name = da.attributeOr("Name", "");
        if (name == "connectivity") conn = &da;
        else if (name == "offsets") offs = &da;
        else if (name == "types") typs = &da;
        else if (name == "faces" || name == "faceoffsets")
          throw InputError(path, vtu.describe(da), "polyhedral cells are not supported");
      }
      if (!conn || !offs || !typs)
        scanner.error(cellsEl->offset, "<Cells> needs DataArrays named connectivity, offsets and types");
      offsets = vtu.values(*offs, ncells);
      types = vtu.values(*typs, ncells);
      double previous = 0;
      for (int64_t c = 0; c < ncells; ++c) {
        if (!(offsets[size_t(c)] >= previous) || offsets[size_t(c)] > double(INT32_MAX))
          throw InputError(path, vtu.describe(*offs), "offsets must be non-decreasing (cell " + std::to_string(c) + ")");
        previous = offsets[size_t(c)];
      }
      connectivity = vtu.values(*conn, ncells > 0 ? int64_t(offsets.back()) : -1);
    }

    std::vector<int32_t> tetsPerCell(size_t(ncells), 0);
    std::vector<int32_t> ids;
    for (int64_t c = 0; c < ncells; ++c) {
      const auto begin = size_t(c == 0 ? 0.0 : offsets[size_t(c - 1)]);
      const auto end = size_t(offsets[size_t(c)]);
      const double t = types[size_t(c)];
      const bool volumetric = t >= 10 && t <= 14;
      const FlatCell* flat = nullptr;
      for (const FlatCell& f : kFlatCells)
        if (double(f.vtkType) == t) flat = &f;
      if (!volumetric && flat == nullptr)
        throw InputError(path, "cell " + std::to_string(c), "unsupported VTK cell type " + std::to_string(t) +
                                                                " (linear cells only: types 1-14)");
      const CellType type = volumetric ? CellType(int(t)) : CellType::Tetra;
      const int vertices = volumetric ? cellVertexCount(type) : flat->vertices;
      const char* name = volumetric ? cellTypeName(type) : flat->name;
      if (vertices >= 0 && end - begin != size_t(vertices))
        throw InputError(path, "cell " + std::to_string(c), std::string(name) + " needs " + std::to_string(vertices) +
                                                                " vertices, has " + std::to_string(end - begin));
      ++diag.source_cells[name];
      ids.clear();
      for (size_t k = begin; k < end; ++k) {
        const double id = connectivity[k];
        if (!(id >= 0 && id < double(npts)) || id != std::floor(id))
          throw InputError(path, "cell " + std::to_string(c),
                           "vertex index " + std::to_string(id) + " out of range [0, " + std::to_string(npts) + ")");
        ids.push_back(base + int32_t(id));
      }
      if (!volumetric) {
        ++diag.skipped_cells;
        continue;
      }
      tetsPerCell[size_t(c)] = appendCellAsTets(type, std::span<const int32_t>(ids), mesh.points, mesh.tets, diag);
    }

    // Fields: point data as read; cell data repeated on each tet of its cell.
    auto readFields = [&](const char* section, FieldLocation location, int64_t count) {
      const XmlElement* data = child(piece, section);
      if (data == nullptr) return;
      for (const XmlElement& da : data->children) {
        if (da.name != "DataArray") continue;
        const std::string name = da.attributeOr("Name", "");
        if (name.empty()) throw InputError(path, vtu.describe(da), "DataArray without a Name");
        const int comps = vtu.components(da);
        const std::vector<double> v = vtu.values(da, comps * count);
        MeshField* field = nullptr;
        for (MeshField& f : mesh.fields)
          if (f.name == name && f.location == location) field = &f;
        if (field == nullptr) {
          if (pieceIndex > 0)
            throw InputError(path, vtu.describe(da), "field not present in the earlier pieces");
          mesh.fields.push_back(MeshField{name, location, comps, {}});
          field = &mesh.fields.back();
        } else if (field->components != comps) {
          throw InputError(path, vtu.describe(da), "NumberOfComponents differs from the earlier pieces");
        }
        if (location == FieldLocation::Vertex) {
          field->values.insert(field->values.end(), v.begin(), v.end());
        } else {
          for (int64_t c = 0; c < count; ++c)
            for (int32_t k = 0; k < tetsPerCell[size_t(c)]; ++k)
              field->values.insert(field->values.end(), v.begin() + c * comps, v.begin() + (c + 1) * comps);
        }
      }
    };
    readFields("PointData", FieldLocation::Vertex, npts);
    readFields("CellData", FieldLocation::Cell, ncells);
  }
  if (diag.skipped_cells > 0)
    diag.notes.push_back("VTU: " + std::to_string(diag.skipped_cells) + " cells of dimension < 3 ignored");
  for (const MeshField& f : mesh.fields) {
    const size_t n = f.location == FieldLocation::Vertex ? mesh.points.size() : mesh.tets.size();
    if (f.values.size() != n * size_t(f.components))
      throw InputError(path, "field '" + f.name + "'", "not present in every piece");
  }
  return mesh;
}

}  // namespace vkvr
