#include "mesh/vtk_xml.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

#include <zlib.h>

#include "mesh/inflate.h"
#include "util/error.h"

namespace vkvr {
namespace {

std::string byteAt(size_t offset) { return "byte " + std::to_string(offset); }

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

struct XmlType {
  const char* name;
  SampleType type;
};
constexpr XmlType kXmlTypes[] = {
    {"Int8", SampleType::Int8},       {"UInt8", SampleType::UInt8},     {"Int16", SampleType::Int16},
    {"UInt16", SampleType::UInt16},   {"Int32", SampleType::Int32},     {"UInt32", SampleType::UInt32},
    {"Int64", SampleType::Int64},     {"UInt64", SampleType::UInt64},   {"Float32", SampleType::Float32},
    {"Float64", SampleType::Float64},
};

}  // namespace

// The decoded bytes of one binary DataArray payload, decoded only as far as
// asked (so a header can bound what follows before anything is allocated).
//
// Base64 is decoded group by group, a padded group ending only that group:
// VTK encodes a binary header and its data as separate base64 streams, other
// writers as one; both decode to header || data this way.
class VtkXmlFile::Payload {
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

const std::string* XmlElement::attribute(const std::string& key) const {
  for (const auto& [k, v] : attributes)
    if (k == key) return &v;
  return nullptr;
}

std::string XmlElement::attributeOr(const std::string& key, const std::string& fallback) const {
  const std::string* v = attribute(key);
  return v ? *v : fallback;
}

const XmlElement* child(const XmlElement& e, const std::string& name) {
  for (const XmlElement& c : e.children)
    if (c.name == name) return &c;
  return nullptr;
}

VtkXmlFile::VtkXmlFile(const std::filesystem::path& file, const std::string& type) : path_(file.string()) {
  {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(path_, "", "cannot open file");
    doc_.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  XmlScanner scanner(doc_, path_);
  root_ = scanner.parseDocument();
  if (root_.name != "VTKFile") scanner.error(root_.offset, "expected <VTKFile>, found <" + root_.name + ">");
  const std::string found = root_.attributeOr("type", "");
  if (found != type)
    scanner.error(root_.offset, "only VTKFile type=\"" + type + "\" is read here, got \"" + found + "\"");
  const std::string order = root_.attributeOr("byte_order", "LittleEndian");
  if (order != "LittleEndian" && order != "BigEndian")
    scanner.error(root_.offset, "byte_order must be LittleEndian or BigEndian, got \"" + order + "\"");
  bigEndian_ = order == "BigEndian";
  const std::string headerType = root_.attributeOr("header_type", "UInt32");
  if (headerType != "UInt32" && headerType != "UInt64")
    scanner.error(root_.offset, "header_type must be UInt32 or UInt64, got \"" + headerType + "\"");
  headerSize_ = headerType == "UInt32" ? 4 : 8;
  const std::string compressor = root_.attributeOr("compressor", "");
  if (!compressor.empty() && compressor != "vtkZLibDataCompressor")
    scanner.error(root_.offset, "unsupported compressor \"" + compressor + "\" (only vtkZLibDataCompressor)");
  zlib_ = !compressor.empty();
  appended_ = child(root_, "AppendedData");
  if (appended_) {
    const std::string encoding = appended_->attributeOr("encoding", "raw");
    if (encoding != "raw" && encoding != "base64")
      scanner.error(appended_->offset, "AppendedData encoding must be raw or base64, got \"" + encoding + "\"");
    appendedBase64_ = encoding == "base64";
  }
  dataset_ = child(root_, type);
  if (dataset_ == nullptr) scanner.error(root_.offset, "missing <" + type + ">");
}

std::string VtkXmlFile::describe(const XmlElement& e) const {
  if (e.name == "DataArray") return "<DataArray Name=\"" + e.attributeOr("Name", "") + "\"> at " + byteAt(e.offset);
  return "<" + e.name + "> at " + byteAt(e.offset);
}

void VtkXmlFile::fail(const XmlElement& e, const std::string& what) const { throw InputError(path_, describe(e), what); }

int64_t VtkXmlFile::countAttribute(const XmlElement& e, const char* key) const {
  const std::string* s = e.attribute(key);
  if (s == nullptr) fail(e, std::string("missing ") + key);
  int64_t v = -1;
  const auto [end, ec] = std::from_chars(s->data(), s->data() + s->size(), v);
  if (ec != std::errc() || end != s->data() + s->size() || v < 0 || v > int64_t(1) << 31)
    fail(e, std::string(key) + " must be a non-negative integer below 2^31, got '" + *s + "'");
  return v;
}

std::vector<double> VtkXmlFile::numbersAttribute(const XmlElement& e, const char* key, size_t n,
                                                 const std::vector<double>* fallback) const {
  const std::string* s = e.attribute(key);
  if (s == nullptr) {
    if (fallback) return *fallback;
    fail(e, std::string("missing ") + key + " (" + std::to_string(n) + " numbers)");
  }
  std::vector<double> out;
  const char* p = s->data();
  const char* end = p + s->size();
  for (;;) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    double v = 0;
    const auto [next, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next))) || !std::isfinite(v))
      fail(e, std::string(key) + " must be " + std::to_string(n) + " finite numbers, got '" + *s + "'");
    out.push_back(v);
    p = next;
  }
  if (out.size() != n) fail(e, std::string(key) + " must be " + std::to_string(n) + " numbers, got '" + *s + "'");
  return out;
}

int VtkXmlFile::components(const XmlElement& da) const {
  const std::string s = da.attributeOr("NumberOfComponents", "1");
  int c = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), c);
  if (ec != std::errc() || end != s.data() + s.size() || c < 1 || c > 64)
    fail(da, "NumberOfComponents must be a positive integer, got '" + s + "'");
  return c;
}

SampleType VtkXmlFile::type(const XmlElement& da) const {
  const std::string name = da.attributeOr("type", "");
  for (const XmlType& t : kXmlTypes)
    if (name == t.name) return t.type;
  fail(da, "unsupported type '" + name + "'");
}

uint64_t VtkXmlFile::headerValue(const uint8_t* p) const {
  return headerSize_ == 4 ? loadValue<uint32_t>(p, bigEndian_) : loadValue<uint64_t>(p, bigEndian_);
}

std::vector<double> VtkXmlFile::values(const XmlElement& da, int64_t expected) const {
  const std::string where = describe(da);
  const SampleType sampleType = type(da);
  const std::string format = da.attributeOr("format", "ascii");
  std::vector<double> out;
  if (format == "ascii") {
    const char* p = doc_.data() + da.textBegin;
    const char* end = doc_.data() + da.textEnd;
    for (;;) {
      while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
      if (p >= end) break;
      double v = 0;
      const auto [next, ec] = std::from_chars(p, end, v);
      if (ec != std::errc() || (next < end && !std::isspace(static_cast<unsigned char>(*next)))) {
        const char* tokEnd = p;
        while (tokEnd < end && !std::isspace(static_cast<unsigned char>(*tokEnd))) ++tokEnd;
        throw InputError(path_, byteAt(size_t(p - doc_.data())),
                         where + ": expected a number, got '" + std::string(p, std::min<size_t>(tokEnd - p, 32)) + "'");
      }
      out.push_back(v);
      if (expected >= 0 && int64_t(out.size()) > expected) break;
      p = next;
    }
  } else if (format == "binary") {
    Payload payload(doc_, da.textBegin, da.textEnd, true, path_, where);
    out = decodeBinary(payload, sampleType, expected, where);
  } else if (format == "appended") {
    if (appended_ == nullptr) throw InputError(path_, where, "format=\"appended\" but the file has no <AppendedData>");
    const std::string offText = da.attributeOr("offset", "");
    uint64_t offset = 0;
    const auto [end, ec] = std::from_chars(offText.data(), offText.data() + offText.size(), offset);
    if (ec != std::errc() || end != offText.data() + offText.size())
      throw InputError(path_, where, "appended DataArray needs a non-negative integer offset, got '" + offText + "'");
    const size_t length = appended_->textEnd - appended_->textBegin;
    if (offset >= length)
      throw InputError(path_, where, "appended offset " + offText + " is past the end of the appended data (" +
                                         std::to_string(length) + " bytes)");
    Payload payload(doc_, appended_->textBegin + offset, appended_->textEnd, appendedBase64_, path_, where);
    out = decodeBinary(payload, sampleType, expected, where);
  } else {
    throw InputError(path_, where, "unsupported format '" + format + "' (expected ascii, binary or appended)");
  }
  if (expected >= 0 && int64_t(out.size()) != expected)
    throw InputError(path_, where, "expected " + std::to_string(expected) + " values, found " +
                                       (int64_t(out.size()) > expected ? "more" : std::to_string(out.size())));
  return out;
}

std::vector<double> VtkXmlFile::decodeBinary(Payload& payload, SampleType type, int64_t expected,
                                             const std::string& where) const {
  const size_t hs = headerSize_;
  const size_t size = sampleSize(type);
  std::vector<uint8_t> inflated;
  const uint8_t* data = nullptr;
  uint64_t nbytes = 0;
  if (!zlib_) {
    nbytes = headerValue(payload.first(hs, "the byte-count header"));
    if (nbytes > payload.capacity())
      throw InputError(path_, where, "header says " + std::to_string(nbytes) + " bytes but only " +
                                         std::to_string(payload.capacity()) + " can follow");
    data = payload.first(hs + nbytes, "the array data") + hs;
  } else {
    const uint64_t nblocks = headerValue(payload.first(hs, "the compression header"));
    if (nblocks > payload.capacity() / hs)
      throw InputError(path_, where, "compression header claims " + std::to_string(nblocks) +
                                         " blocks, more than the data can hold");
    const size_t headerBytes = hs * (3 + size_t(nblocks));
    const uint8_t* h = payload.first(headerBytes, "the compression header");
    const uint64_t blockSize = headerValue(h + hs);
    const uint64_t lastSize = headerValue(h + 2 * hs);
    uint64_t compressedTotal = 0;
    for (uint64_t b = 0; b < nblocks; ++b) {
      const uint64_t csize = headerValue(h + (3 + b) * hs);
      if (csize > payload.capacity() - compressedTotal)
        throw InputError(path_, where, "compressed block " + std::to_string(b) + " claims " + std::to_string(csize) +
                                           " bytes, more than the data can hold");
      compressedTotal += csize;
    }
    // Refuse absurd sizes before allocating.
    const uint64_t bound = Inflater::maxInflated(compressedTotal);
    // (VTK writes its block size, 32768, even for one short block.)
    if ((nblocks > 1 && blockSize > bound) || lastSize > blockSize)
      throw InputError(path_, where, "compression header inconsistent (block size " + std::to_string(blockSize) +
                                         ", last block " + std::to_string(lastSize) + ", compressed total " +
                                         std::to_string(compressedTotal) + ")");
    nbytes = nblocks == 0 ? 0 : (nblocks - 1) * blockSize + (lastSize != 0 ? lastSize : blockSize);
    if ((expected >= 0 && nbytes != uint64_t(expected) * size) || nbytes > bound)
      throw InputError(path_, where, "compression header gives " + std::to_string(nbytes) + " bytes, expected " +
                                         (expected >= 0 ? std::to_string(uint64_t(expected) * size)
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
        throw InputError(path_, where, "zlib block " + std::to_string(b) + " of " + std::to_string(nblocks) +
                                           " is corrupt (" + (rc == Z_OK ? "wrong size" : zError(rc)) + ")");
      in += csize;
    }
    data = inflated.data();
  }
  if (nbytes % size != 0)
    throw InputError(path_, where, std::to_string(nbytes) + " bytes is not a whole number of " +
                                       sampleTypeName(type) + " values");
  if (expected >= 0 && nbytes != uint64_t(expected) * size)
    throw InputError(path_, where, "expected " + std::to_string(expected) + " values (" +
                                       std::to_string(uint64_t(expected) * size) + " bytes), header says " +
                                       std::to_string(nbytes) + " bytes");
  std::vector<double> out(nbytes / size);
  loadSamples(type, data, out.size(), bigEndian_, out.data());
  return out;
}

bool Extent::contains(const Extent& e) const {
  for (size_t a = 0; a < 3; ++a)
    if (e.bounds[2 * a] < bounds[2 * a] || e.bounds[2 * a + 1] > bounds[2 * a + 1]) return false;
  return true;
}

std::string Extent::text() const {
  std::string s;
  for (int64_t b : bounds) {
    if (!s.empty()) s += ' ';
    s += std::to_string(b);
  }
  return s;
}

Extent VtkXmlFile::extentAttribute(const XmlElement& e, const char* key) const {
  const std::vector<double> v = numbersAttribute(e, key, 6);
  Extent ext;
  for (size_t k = 0; k < 6; ++k) {
    if (v[k] != std::floor(v[k]) || std::abs(v[k]) > double(int64_t(1) << 31))
      fail(e, std::string(key) + " must be six integers (below 2^31 in magnitude)");
    ext.bounds[k] = int64_t(v[k]);
  }
  for (int a = 0; a < 3; ++a)
    if (ext.samples(a) < 0)
      fail(e, std::string(key) + " \"" + ext.text() + "\": axis " + std::to_string(a) +
                  " ends before it starts (upper index below lower index - 1)");
  return ext;
}

Extent VtkXmlFile::wholeExtent() const {
  const Extent whole = extentAttribute(dataset(), "WholeExtent");
  const double samples = double(whole.samples(0)) * double(whole.samples(1)) * double(whole.samples(2));
  const int64_t longest = std::max({whole.samples(0), whole.samples(1), whole.samples(2)});
  if (samples > double(std::numeric_limits<int32_t>::max()) || longest > std::numeric_limits<int32_t>::max())
    fail(dataset(), "WholeExtent \"" + whole.text() + "\" gives too many samples for 32-bit indices");
  if (samples > double(Inflater::maxInflated(doc_.size())))
    fail(dataset(), "WholeExtent \"" + whole.text() + "\" gives " + std::to_string(int64_t(samples)) +
                        " samples, more than a file of " + std::to_string(doc_.size()) + " bytes can hold");
  return whole;
}

std::vector<std::pair<const XmlElement*, Extent>> VtkXmlFile::pieces(const Extent& whole) const {
  std::vector<std::pair<const XmlElement*, Extent>> out;
  for (const XmlElement& piece : dataset().children) {
    if (piece.name != "Piece") continue;
    const Extent e = extentAttribute(piece, "Extent");
    if (e.empty()) continue;
    if (!whole.contains(e))
      fail(piece, "Extent \"" + e.text() + "\" lies outside the WholeExtent \"" + whole.text() + "\"");
    out.emplace_back(&piece, e);
  }
  if (out.empty()) fail(dataset(), "no <Piece> with a non-empty Extent");
  return out;
}

std::vector<MeshField> VtkXmlFile::structuredFields(const Extent& whole) const {
  // Every array of every piece is decoded first, so that the arrays over the
  // whole extent are allocated only once the data to fill them is there.
  struct PieceArray {
    size_t field, piece;
    std::vector<double> values;
  };
  std::vector<MeshField> fields;
  std::vector<PieceArray> arrays;
  const auto piecesOfWhole = pieces(whole);
  for (size_t p = 0; p < piecesOfWhole.size(); ++p) {
    const XmlElement& piece = *piecesOfWhole[p].first;
    const Extent& extent = piecesOfWhole[p].second;
    std::vector<bool> seen(fields.size());
    for (const FieldLocation location : {FieldLocation::Vertex, FieldLocation::Cell}) {
      const bool cells = location == FieldLocation::Cell;
      const XmlElement* section = child(piece, cells ? "CellData" : "PointData");
      if (section == nullptr) continue;
      int64_t count = 1;
      for (int a = 0; a < 3; ++a) count *= extent.samples(a) - (cells ? 1 : 0);
      for (const XmlElement& da : section->children) {
        if (da.name != "DataArray") continue;
        const std::string name = da.attributeOr("Name", "");
        if (name.empty()) fail(da, "DataArray without a Name");
        const int comps = components(da);
        size_t f = 0;
        while (f < fields.size() && !(fields[f].name == name && fields[f].location == location)) ++f;
        if (f == fields.size()) {
          if (p > 0) fail(da, "array not present in the first piece");
          fields.push_back(MeshField{name, location, comps, {}, sampleTypeName(type(da))});
          seen.push_back(false);
        } else if (fields[f].components != comps) {
          fail(da, "NumberOfComponents differs from the first piece's");
        }
        if (seen[f]) fail(da, "a second array named '" + name + "' in this piece");
        seen[f] = true;
        arrays.push_back({f, p, values(da, count * comps)});
      }
    }
    if (std::find(seen.begin(), seen.end(), false) != seen.end())
      fail(piece, "does not hold every array of the first piece");
  }
  for (size_t f = 0; f < fields.size(); ++f) {
    MeshField& field = fields[f];
    const bool cells = field.location == FieldLocation::Cell;
    const auto comps = size_t(field.components);
    std::array<int64_t, 3> wn{};
    for (int a = 0; a < 3; ++a) wn[size_t(a)] = whole.samples(a) - (cells ? 1 : 0);
    const auto wholeCount = size_t(wn[0] * wn[1] * wn[2]);
    size_t decoded = 0;
    for (const PieceArray& pa : arrays)
      if (pa.field == f) decoded += pa.values.size() / comps;
    const std::string missing = "the pieces do not cover the WholeExtent \"" + whole.text() + "\": array '" +
                                field.name + "' has ";
    if (decoded < wholeCount)
      fail(dataset(), missing + std::to_string(decoded) + " values for " + std::to_string(wholeCount) +
                          (cells ? " cells" : " samples"));
    field.values.resize(wholeCount * comps);
    std::vector<uint8_t> covered(wholeCount);
    for (const PieceArray& pa : arrays) {
      if (pa.field != f) continue;
      const Extent& extent = piecesOfWhole[pa.piece].second;
      std::array<int64_t, 3> n{}, off{};
      for (int a = 0; a < 3; ++a) {
        n[size_t(a)] = extent.samples(a) - (cells ? 1 : 0);
        off[size_t(a)] = extent.bounds[size_t(2 * a)] - whole.bounds[size_t(2 * a)];
      }
      for (int64_t k = 0; k < n[2]; ++k)
        for (int64_t j = 0; j < n[1]; ++j)
          for (int64_t i = 0; i < n[0]; ++i) {
            const auto from = size_t(i + n[0] * (j + n[1] * k));
            const auto to = size_t((i + off[0]) + wn[0] * ((j + off[1]) + wn[1] * (k + off[2])));
            std::copy_n(pa.values.begin() + ptrdiff_t(from * comps), comps,
                        field.values.begin() + ptrdiff_t(to * comps));
            covered[to] = 1;
          }
    }
    const auto hole = std::find(covered.begin(), covered.end(), uint8_t(0));
    if (hole != covered.end())
      fail(dataset(), missing + "no value for " + (cells ? "cell " : "sample ") +
                          std::to_string(hole - covered.begin()) + " (i fastest)");
  }
  return fields;
}

}  // namespace vkvr
