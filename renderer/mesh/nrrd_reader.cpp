// NRRD reader, after Teem's definition of the format (NRRD0001-NRRD0005):
// the header's fields parsed once into typed values (an unknown or repeated
// field is an error, comments and key:=value pairs are read past), then the
// data, attached after the header's blank line or in the detached header's
// data file, after its line skip and byte skip. vkvr reads 3-D scalar
// volumes; anything else is refused by name.
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/inflate.h"
#include "mesh/readers.h"
#include "mesh/sample_type.h"
#include "mesh/scanner.h"
#include "util/error.h"

namespace vkvr {
namespace {

struct NrrdType {
  const char* spellings;  // '|'-separated, as the format lists them
  SampleType type;
};
constexpr NrrdType kTypes[] = {
    {"signed char|int8|int8_t", SampleType::Int8},
    {"uchar|unsigned char|uint8|uint8_t", SampleType::UInt8},
    {"short|short int|signed short|signed short int|int16|int16_t", SampleType::Int16},
    {"ushort|unsigned short|unsigned short int|uint16|uint16_t", SampleType::UInt16},
    {"int|signed int|int32|int32_t", SampleType::Int32},
    {"uint|unsigned int|uint32|uint32_t", SampleType::UInt32},
    {"longlong|long long|long long int|signed long long|signed long long int|int64|int64_t", SampleType::Int64},
    {"ulonglong|unsigned long long|unsigned long long int|uint64|uint64_t", SampleType::UInt64},
    {"float", SampleType::Float32},
    {"double", SampleType::Float64},
};

// Every field of the format, by its canonical name; the second spelling is
// the format's older one without the space.
constexpr const char* kFields[][2] = {
    {"type", ""},          {"dimension", ""},         {"sizes", ""},          {"encoding", ""},
    {"endian", ""},        {"content", ""},           {"min", ""},            {"max", ""},
    {"old min", "oldmin"}, {"old max", "oldmax"},     {"data file", "datafile"}, {"line skip", "lineskip"},
    {"byte skip", "byteskip"}, {"number", ""},        {"sample units", "sampleunits"}, {"block size", "blocksize"},
    {"space", ""},         {"space dimension", ""},   {"space units", ""},    {"space origin", ""},
    {"space directions", ""}, {"measurement frame", ""}, {"spacings", ""},    {"thicknesses", ""},
    {"axis mins", "axismins"}, {"axis maxs", "axismaxs"}, {"centers", "centerings"}, {"labels", ""},
    {"units", ""},         {"kinds", ""},
};

// The named 3-D spaces ("space:"); their "-time" forms are 4-D.
constexpr const char* kSpaces3d[] = {"right-anterior-superior", "ras", "left-anterior-superior", "las",
                                     "left-posterior-superior", "lps", "scanner-xyz", "3d-right-handed",
                                     "3d-left-handed"};

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string trim(std::string_view s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return "";
  return std::string(s.substr(b, s.find_last_not_of(" \t\r") - b + 1));
}

std::vector<std::string> words(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string readWhole(const std::filesystem::path& file, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::exists(file, ec) && !std::filesystem::is_regular_file(file, ec))
    throw InputError(file.string(), "", what + " is not a regular file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open " + what);
  std::ostringstream ss;
  ss << in.rdbuf();
  return std::move(ss).str();
}

class NrrdReader {
 public:
  explicit NrrdReader(const std::filesystem::path& file) : file_(file), path_(file.string()) {}
  RegularGrid read();

 private:
  struct Field {
    std::string value;
    size_t line;
  };
  [[noreturn]] void failAt(size_t line, const std::string& what) const {
    throw InputError(path_, "line " + std::to_string(line), what);
  }
  [[noreturn]] void failField(const char* name, const std::string& what) const {
    failAt(fields_.at(name).line, std::string(name) + ": " + what);
  }
  const Field* field(const char* name) const {
    const auto it = fields_.find(name);
    return it == fields_.end() ? nullptr : &it->second;
  }
  void parseHeader();
  double number(const char* name, std::string_view text) const;
  int64_t integer(const char* name, int64_t min, int64_t max) const;
  std::vector<double> numbers(const char* name, bool allowNan) const;
  glm::dvec3 vector(const char* name, std::string_view text) const;
  struct Placement {
    glm::dmat3 step{1.0};  // columns: the physical step along each index axis
    glm::dvec3 origin{0.0};
    size_t line = 0;       // of the field that gives the steps
  };
  Placement placement() const;
  std::vector<double> readData(SampleType type, size_t count, std::string& note) const;

  std::filesystem::path file_;
  std::string path_, header_;
  std::map<std::string, Field> fields_;
  size_t dataOffset_ = std::string::npos;  // after the header's blank line, if there is one
};

void NrrdReader::parseHeader() {
  header_ = readWhole(file_, "file");
  size_t pos = 0, line = 0;
  auto nextLine = [&](std::string_view& out) {
    if (pos >= header_.size()) return false;
    const size_t end = header_.find('\n', pos);
    const size_t stop = end == std::string::npos ? header_.size() : end;
    out = std::string_view(header_).substr(pos, stop - pos);
    if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
    pos = end == std::string::npos ? header_.size() : end + 1;
    ++line;
    return true;
  };
  std::string_view text;
  if (!nextLine(text) || text.size() != 8 || text.substr(0, 7) != "NRRD000" || text[7] < '1' || text[7] > '5')
    failAt(1, "not a NRRD file: expected the magic NRRD0001 to NRRD0005 on line 1, found " + printable(text));
  while (nextLine(text)) {
    if (text.empty()) {
      dataOffset_ = pos;
      return;
    }
    if (text[0] == '#') continue;
    const size_t colon = text.find(':');
    if (colon != std::string_view::npos && colon + 1 < text.size() && text[colon + 1] == '=') continue;  // key:=value
    if (colon == std::string_view::npos || colon == 0)
      failAt(line, "expected 'field: value', a '#' comment or 'key:=value', found " + printable(text));
    const std::string name = lower(text.substr(0, colon));
    const char* canonical = nullptr;
    for (const auto& f : kFields)
      if (name == f[0] || (*f[1] && name == f[1])) canonical = f[0];
    if (canonical == nullptr) failAt(line, "unknown NRRD field " + printable(name));
    if (fields_.count(canonical))
      failAt(line, "field '" + std::string(canonical) + "' given twice (also on line " +
                       std::to_string(fields_.at(canonical).line) + ")");
    fields_[canonical] = {trim(text.substr(colon + 1)), line};
    // "data file: LIST": the header's remaining lines name the data files.
    if (std::string_view(canonical) == "data file" && fields_[canonical].value.rfind("LIST", 0) == 0) return;
  }
}

double NrrdReader::number(const char* name, std::string_view text) const {
  double v = 0;
  const std::string t = lower(text);
  if (t == "nan") return std::nan("");
  const char* b = text.data() + (!text.empty() && text[0] == '+');
  const auto [end, ec] = std::from_chars(b, text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    failField(name, "expected a finite number, found " + printable(text));
  return v;
}

int64_t NrrdReader::integer(const char* name, int64_t min, int64_t max) const {
  const std::string& t = fields_.at(name).value;
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size() || v < min || v > max)
    failField(name, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "], found " +
                        printable(t));
  return v;
}

// One number per axis.
std::vector<double> NrrdReader::numbers(const char* name, bool allowNan) const {
  const std::vector<std::string> w = words(fields_.at(name).value);
  if (w.size() != 3) failField(name, "expected 3 values (one per axis), found " + std::to_string(w.size()));
  std::vector<double> out;
  for (const std::string& s : w) {
    out.push_back(number(name, s));
    if (!allowNan && std::isnan(out.back())) failField(name, "every axis of a 3-D volume needs a value, found nan");
  }
  return out;
}

// "(x,y,z)", blanks allowed around the numbers.
glm::dvec3 NrrdReader::vector(const char* name, std::string_view text) const {
  const std::string t = trim(text);
  if (t.size() < 2 || t.front() != '(' || t.back() != ')')
    failField(name, "expected a vector (x,y,z), found " + printable(t));
  std::vector<std::string> parts;
  std::string_view inner = std::string_view(t).substr(1, t.size() - 2);
  for (size_t comma; (comma = inner.find(',')) != std::string_view::npos; inner.remove_prefix(comma + 1))
    parts.push_back(trim(inner.substr(0, comma)));
  parts.push_back(trim(inner));
  if (parts.size() != 3)
    failField(name, "expected a vector of 3 components (a 3-D space), found " + std::to_string(parts.size()));
  glm::dvec3 v;
  for (int k = 0; k < 3; ++k) {
    v[k] = number(name, parts[size_t(k)]);
    if (std::isnan(v[k])) failField(name, "expected finite components, found nan");
  }
  return v;
}

// Sample (i, j, k) at space origin + the space directions times (i, j, k);
// without directions, at axis min + i spacing (half a spacing further for
// cell-centred axes), or the origin; spacing 1 where nothing is given.
// Checked with the header, applied once the data are read.
NrrdReader::Placement NrrdReader::placement() const {
  const Field* space = field("space");
  const Field* spaceDim = field("space dimension");
  if (space && spaceDim) failField("space dimension", "not allowed together with 'space' (line " +
                                                          std::to_string(space->line) + ")");
  if (space) {
    const std::string name = lower(space->value);
    bool known = false;
    for (const char* s : kSpaces3d) known = known || name == s;
    if (!known)
      failField("space", "expected a 3-D space (right-anterior-superior, left-anterior-superior, "
                         "left-posterior-superior, scanner-xyz, 3D-right-handed, 3D-left-handed or RAS, LAS, "
                         "LPS), found " + printable(space->value));
  }
  if (spaceDim && integer("space dimension", 1, 16) != 3)
    failField("space dimension", spaceDim->value + ": vkvr reads volumes in 3-D space only");

  Placement p;
  glm::dmat3& step = p.step;
  glm::dvec3& origin = p.origin;
  const char* where = "sizes";
  if (const Field* directions = field("space directions")) {
    std::string_view rest = directions->value;
    for (int a = 0; a < 3; ++a) {
      const size_t open = rest.find_first_not_of(" \t");
      if (open == std::string_view::npos)
        failField("space directions", "expected 3 vectors, found " + std::to_string(a));
      if (rest.substr(open, 4) == "none")
        failField("space directions", "axis " + std::to_string(a) + " is 'none': vkvr reads scalar volumes, "
                                      "whose three axes are all spatial");
      const size_t close = rest.find(')', open);
      if (close == std::string_view::npos) failField("space directions", "unterminated vector (missing ')')");
      step[a] = vector("space directions", rest.substr(open, close - open + 1));
      rest.remove_prefix(close + 1);
    }
    if (trim(rest) != "") failField("space directions", "expected 3 vectors, found more");
    if (const Field* spacings = field("spacings")) {
      for (double s : numbers("spacings", true))
        if (!std::isnan(s))
          failAt(spacings->line, "spacings: not allowed together with space directions (line " +
                                     std::to_string(directions->line) + "), which hold the spacing");
    }
    where = "space directions";
  } else if (field("spacings")) {
    const std::vector<double> s = numbers("spacings", false);
    step = glm::dmat3(glm::dvec3(s[0], 0, 0), glm::dvec3(0, s[1], 0), glm::dvec3(0, 0, s[2]));
    where = "spacings";
    if (field("axis mins")) {
      const std::vector<double> mins = numbers("axis mins", true);
      std::vector<std::string> centers(3, "node");
      if (const Field* c = field("centers")) {
        centers = words(c->value);
        if (centers.size() != 3) failField("centers", "expected 3 values (one per axis)");
      }
      for (int a = 0; a < 3; ++a)
        if (!std::isnan(mins[size_t(a)]))
          origin[a] = mins[size_t(a)] + (lower(centers[size_t(a)]) == "cell" ? 0.5 * s[size_t(a)] : 0.0);
    }
  }
  if (field("space origin")) {
    origin = vector("space origin", fields_.at("space origin").value);
  }
  p.line = fields_.at(where).line;
  return p;
}

std::vector<double> NrrdReader::readData(SampleType type, size_t count, std::string& note) const {
  const std::string encoding = lower(fields_.at("encoding").value);
  const bool raw = encoding == "raw", gzip = encoding == "gzip" || encoding == "gz";
  const bool ascii = encoding == "ascii" || encoding == "text" || encoding == "txt";
  if (!raw && !gzip && !ascii)
    failField("encoding", "expected raw, gzip (gz) or ascii (text, txt), found " + printable(encoding) +
                              (encoding == "bzip2" || encoding == "bz2" || encoding == "hex" ? " (not read by vkvr)"
                                                                                             : ""));
  const size_t size = sampleSize(type);
  bool big = false;
  if (const Field* e = field("endian")) {
    const std::string v = lower(e->value);
    if (v != "little" && v != "big") failField("endian", "expected little or big, found " + printable(e->value));
    big = v == "big";
  } else if (size > 1 && !ascii) {
    failField("encoding", std::string(sampleTypeName(type)) + " samples in " + encoding +
                              " encoding need an 'endian' field (little or big)");
  }
  const int64_t lineSkip = field("line skip") ? integer("line skip", 0, int64_t(1) << 40) : 0;
  const int64_t byteSkip = field("byte skip") ? integer("byte skip", -1, int64_t(1) << 40) : 0;
  if (byteSkip == -1 && ascii) failField("byte skip", "-1 (data at the end) needs raw or gzip encoding");

  // The data's bytes: the header's own file after its blank line, or the data file.
  std::string detached;
  std::string name = path_;
  size_t pos = dataOffset_;
  if (const Field* df = field("data file")) {
    const std::vector<std::string> w = words(df->value);
    if (w.empty()) failField("data file", "expected a file name");
    if (w[0] == "LIST" || w.size() > 1 || w[0].find('%') != std::string::npos)
      failField("data file", "multi-file data (LIST or a name pattern) is not read; expected one file name");
    std::filesystem::path data = w[0];
    if (data.is_relative()) data = file_.parent_path() / data;
    detached = readWhole(data, "data file named on line " + std::to_string(df->line) + " of " + path_);
    name = data.string();
    pos = 0;
  } else if (dataOffset_ == std::string::npos) {
    throw InputError(path_, "line " + std::to_string(std::count(header_.begin(), header_.end(), '\n') + 1),
                     "the header ends without the blank line before attached data, and names no data file");
  }
  const std::string& bytes = field("data file") ? detached : header_;
  const std::string of = name == path_ ? "" : " (data file of " + path_ + ")";
  auto failByte = [&](size_t at, const std::string& what) -> void {
    throw InputError(name, "byte " + std::to_string(at), what + of);
  };
  for (int64_t l = 0; l < lineSkip; ++l) {
    const size_t nl = bytes.find('\n', pos);
    if (nl == std::string::npos)
      failByte(pos, "line skip " + std::to_string(lineSkip) + ": the data ends after " + std::to_string(l) + " lines");
    pos = nl + 1;
  }

  std::vector<double> out(0);
  const uint64_t need = uint64_t(count) * size;
  if (raw) {
    if (byteSkip == -1) {
      if (need > bytes.size() - pos)
        failByte(pos, "byte skip -1: the data needs " + std::to_string(need) + " bytes, the file has " +
                          std::to_string(bytes.size() - pos) + " after the header and skipped lines");
      pos = bytes.size() - size_t(need);
    } else {
      if (uint64_t(byteSkip) > bytes.size() - pos)
        failByte(pos, "byte skip " + std::to_string(byteSkip) + " runs past the end of the data");
      pos += size_t(byteSkip);
    }
    if (need > bytes.size() - pos)
      failByte(pos, "the data ends after " + std::to_string(bytes.size() - pos) + " bytes; " +
                        std::to_string(count) + " " + sampleTypeName(type) + " samples need " + std::to_string(need));
    if (const size_t extra = bytes.size() - pos - size_t(need))
      note = std::to_string(extra) + " bytes after the data ignored";
    out.resize(count);
    loadSamples(type, reinterpret_cast<const uint8_t*>(bytes.data() + pos), count, big, out.data());
  } else if (gzip) {
    const size_t compressed = bytes.size() - pos;
    if (need > Inflater::maxInflated(compressed))
      failByte(pos, std::to_string(count) + " " + sampleTypeName(type) + " samples need " + std::to_string(need) +
                        " bytes, more than " + std::to_string(compressed) + " compressed bytes can hold");
    Inflater z(reinterpret_cast<const uint8_t*>(bytes.data() + pos), compressed, name, pos);
    std::vector<uint8_t> data;
    if (byteSkip == -1) {
      // The data are the last bytes of the decompressed stream.
      std::vector<uint8_t> chunk(1 << 16);
      while (const size_t got = z.read(chunk.data(), chunk.size()))
        data.insert(data.end(), chunk.begin(), chunk.begin() + ptrdiff_t(got));
      if (data.size() < need)
        failByte(pos, "the decompressed data holds " + std::to_string(data.size()) + " bytes; " +
                          std::to_string(count) + " samples need " + std::to_string(need));
      if (data.size() > need)
        note = std::to_string(data.size() - need) + " decompressed bytes before the data ignored";
      data.erase(data.begin(), data.end() - ptrdiff_t(need));
    } else {
      std::vector<uint8_t> skipped(size_t(std::min<int64_t>(byteSkip, 1 << 16)));
      for (int64_t left = byteSkip; left > 0;) {
        const size_t got = z.read(skipped.data(), size_t(std::min<int64_t>(left, int64_t(skipped.size()))));
        if (got == 0) failByte(pos, "byte skip " + std::to_string(byteSkip) + " runs past the decompressed data");
        left -= int64_t(got);
      }
      data.resize(size_t(need));
      const size_t got = z.read(data.data(), data.size());
      if (got < need)
        failByte(pos, "the decompressed data ends after " + std::to_string(got) + " bytes; " + std::to_string(count) +
                          " " + sampleTypeName(type) + " samples need " + std::to_string(need));
      if (const uint64_t extra = z.skipToEnd()) note = std::to_string(extra) + " decompressed bytes after the data ignored";
    }
    out.resize(count);
    loadSamples(type, data.data(), count, big, out.data());
  } else {
    if (uint64_t(byteSkip) > bytes.size() - pos)
      failByte(pos, "byte skip " + std::to_string(byteSkip) + " runs past the end of the data");
    pos += size_t(byteSkip);
    // Every value needs a character and a separator.
    if (count > (bytes.size() - pos) / 2 + 1)
      failByte(pos, "the text after the header is too short for " + std::to_string(count) + " values");
    Scanner s(name, bytes);
    s.useByteOffsets();
    s.bytes(pos, "the header and skipped data");
    out.resize(count);
    for (size_t i = 0; i < count; ++i) {
      s.atEnd();
      const size_t at = s.pos();
      const double v = s.number("a sample value");
      if (isIntegral(type) && (v != std::floor(v) || v < sampleMin(type) || v > sampleMax(type)))
        failByte(at, "sample " + std::to_string(i) + " (" + shortNumber(v) + ") is not a " +
                               sampleTypeName(type) + " value");
      out[i] = v;
    }
    if (!s.atEnd()) note = "text after the " + std::to_string(count) + " values ignored";
  }
  return out;
}

RegularGrid NrrdReader::read() {
  parseHeader();
  for (const char* required : {"type", "dimension", "sizes", "encoding"})
    if (!field(required))
      throw InputError(path_, "line 1", std::string("the header has no '") + required + "' field (required)");
  if (integer("dimension", 1, 16) != 3)
    failField("dimension", fields_.at("dimension").value + ": vkvr reads 3-D NRRD volumes only");
  std::string typeName;  // lower case, single blanks
  for (const std::string& w : words(fields_.at("type").value)) {
    if (!typeName.empty()) typeName += ' ';
    typeName += lower(w);
  }
  std::optional<SampleType> type;
  for (const NrrdType& t : kTypes) {
    std::string_view names = t.spellings;
    for (size_t bar; !type; names.remove_prefix(bar + 1)) {
      bar = names.find('|');
      if (names.substr(0, bar) == typeName) type = t.type;
      if (bar == std::string_view::npos) break;
    }
  }
  if (!type)
    failField("type", "expected a scalar type (int8, uint8, int16, uint16, int32, uint32, int64, uint64, float, "
                      "double, or their C spellings), found " + printable(fields_.at("type").value));
  if (const Field* kinds = field("kinds")) {
    const std::vector<std::string> k = words(kinds->value);
    if (k.size() != 3) failField("kinds", "expected 3 values (one per axis)");
    for (int a = 0; a < 3; ++a) {
      const std::string kind = lower(k[size_t(a)]);
      if (kind != "domain" && kind != "space" && kind != "time" && kind != "???" && kind != "none")
        failField("kinds", "axis " + std::to_string(a) + " is of kind '" + k[size_t(a)] +
                               "', not a spatial axis: vkvr reads scalar volumes");
    }
  }

  RegularGrid grid;
  const std::vector<std::string> sizes = words(fields_.at("sizes").value);
  if (sizes.size() != 3) failField("sizes", "expected 3 sizes, found " + std::to_string(sizes.size()));
  for (size_t a = 0; a < 3; ++a) {
    int64_t n = 0;
    const auto [end, ec] = std::from_chars(sizes[a].data(), sizes[a].data() + sizes[a].size(), n);
    if (ec != std::errc() || end != sizes[a].data() + sizes[a].size() || n < 1 || n > INT32_MAX)
      failField("sizes", "expected positive integers, found " + printable(sizes[a]));
    grid.dims[a] = int(n);
  }
  checkDimensions(grid.dims, path_, "line " + std::to_string(fields_.at("sizes").line));
  const size_t count = size_t(grid.pointCount());
  if (field("number") && integer("number", 0, INT64_MAX) != int64_t(count))
    failField("number", "says " + fields_.at("number").value + " samples, the sizes give " + std::to_string(count));
  const Placement p = placement();
  // The data before the lattice's axes are allocated: readData refuses sizes
  // that the data cannot hold before it allocates.
  std::string note;
  grid.fields.push_back(MeshField{"scalar", FieldLocation::Vertex, 1, readData(*type, count, note),
                                  sampleTypeName(*type)});
  setEquallySpaced(grid, p.step, p.origin, path_, "line " + std::to_string(p.line));
  if (!note.empty()) grid.diagnostics.notes.push_back("NRRD: " + note);
  grid.sampleType = sampleTypeName(*type);
  validateGrid(grid, path_);
  return grid;
}

}  // namespace

RegularGrid readNrrd(const std::filesystem::path& file) { return NrrdReader(file).read(); }

}  // namespace vkvr
