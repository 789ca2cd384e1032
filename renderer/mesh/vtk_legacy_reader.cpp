// VTK legacy reader (the "simple legacy format" of the VTK file-format
// document): UNSTRUCTURED_GRID, STRUCTURED_GRID, STRUCTURED_POINTS and
// RECTILINEAR_GRID, ASCII or BINARY (big-endian), cells in the classic
// "CELLS n size" layout or the 5.x OFFSETS/CONNECTIVITY layout, and every
// attribute kind of POINT_DATA / CELL_DATA kept as a MeshField.
#include <algorithm>
#include <cmath>
#include <limits>

#include "mesh/readers.h"
#include "mesh/sample_type.h"
#include "mesh/scanner.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

struct VtkType {
  const char* name;
  SampleType type;  // BINARY blocks hold it big-endian
};

constexpr VtkType kTypes[] = {
    {"unsigned_char", SampleType::UInt8},  {"char", SampleType::Int8},
    {"unsigned_short", SampleType::UInt16}, {"short", SampleType::Int16},
    {"unsigned_int", SampleType::UInt32},  {"int", SampleType::Int32},
    {"unsigned_long", SampleType::UInt64}, {"long", SampleType::Int64},
    {"vtktypeuint64", SampleType::UInt64}, {"vtktypeint64", SampleType::Int64},
    {"vtkidtype", SampleType::Int64},      {"float", SampleType::Float32},
    {"double", SampleType::Float64},
};

// An integer read as a double, without undefined behaviour for garbage:
// anything beyond +-2^62 becomes INT64_MIN, which every range check rejects.
int64_t asInteger(double v) {
  return std::abs(v) < 4.6e18 ? int64_t(v) : std::numeric_limits<int64_t>::min();
}

// An array as read, with where each value came from (for messages).
struct Located {
  std::vector<double> values;
  size_t start = 0;               // byte offset of a binary block
  int elemSize = 0;               // 0 for ASCII (then asciiPos holds each value's offset)
  std::vector<size_t> asciiPos;
  // Past the end (an empty or short array in a message) gives the last value's place.
  size_t at(size_t i) const {
    if (elemSize) return start + i * size_t(elemSize);
    return asciiPos.empty() ? start : asciiPos[std::min(i, asciiPos.size() - 1)];
  }
};

struct RawField {
  MeshField field;  // values per point or per source cell
  size_t pos = 0;
};

enum class Dataset { Unstructured, StructuredGrid, StructuredPoints, Rectilinear };

const char* vtkCellName(int64_t type) {
  switch (type) {
    case 1: return "vertex";
    case 2: return "poly_vertex";
    case 3: return "line";
    case 4: return "poly_line";
    case 5: return "triangle";
    case 6: return "triangle_strip";
    case 7: return "polygon";
    case 8: return "pixel";
    case 9: return "quad";
    case 10: return "tetra";
    case 11: return "voxel";
    case 12: return "hexahedron";
    case 13: return "wedge";
    case 14: return "pyramid";
    default: return nullptr;
  }
}

class VtkLegacyParser {
 public:
  explicit VtkLegacyParser(const std::filesystem::path& file) : s_(file) {}
  GridData parse();

 private:
  const VtkType& type(std::string_view name, size_t pos);
  // Binary data starts on the line after its header line.
  void beginData() {
    if (binary_ && !s_.atLineStart()) s_.skipLine();
  }
  Located readArray(size_t count, const VtkType& t, std::string_view what, bool integral, bool keepPositions,
                    bool requireFinite = false);
  size_t countToken(std::string_view what, int64_t max = std::numeric_limits<int32_t>::max());
  void readPoints();
  void readCells(size_t tokenPos);
  void readCellTypes();
  void readAttribute(std::string_view kw, size_t kwPos);
  void readFieldArrays(bool keep);
  void skipMetadata();
  // sampleType: as stored, or "" where values are converted (colour scalars).
  void addField(const std::string& name, int components, std::vector<double> values, size_t pos,
                const std::string& sampleType);
  GridData build();
  RegularGrid buildLattice();
  // The fields as read, their sizes checked against the points and the source cells.
  std::vector<MeshField> takeFields(size_t points, size_t sourceCells);

  Scanner s_;
  bool binary_ = false;
  Dataset dataset_ = Dataset::Unstructured;
  // Geometry as read.
  std::vector<glm::dvec3> points_;
  bool havePoints_ = false;
  std::array<int64_t, 3> dims_{0, 0, 0};
  bool haveDims_ = false;
  size_t dimsPos_ = 0;
  glm::dvec3 origin_{0.0}, spacing_{1.0};
  size_t spacingPos_ = 0;
  std::string sampleType_;  // the first attribute's stored type
  std::array<Located, 3> axes_;  // rectilinear coordinates
  std::array<bool, 3> haveAxis_{false, false, false};
  std::vector<int64_t> cellOffsets_, cellConn_;
  std::vector<size_t> cellPos_;
  bool haveCells_ = false;
  Located cellTypes_;
  bool haveTypes_ = false;
  // Attributes as read.
  enum class Section { None, Point, Cell } section_ = Section::None;
  size_t sectionCount_ = 0;
  std::vector<RawField> pointFields_, cellFields_;
  struct SectionHeader {
    Section section;
    size_t count, pos;
  };
  std::vector<SectionHeader> sections_;
};

const VtkType& VtkLegacyParser::type(std::string_view name, size_t pos) {
  for (const VtkType& t : kTypes)
    if (equalsIgnoreCase(name, t.name)) return t;
  s_.fail(pos, "unsupported data type " + printable(name) +
                   " (expected unsigned_char, char, unsigned_short, short, unsigned_int, int, unsigned_long, long, "
                   "vtktypeint64, vtktypeuint64, vtkIdType, float or double)");
}

size_t VtkLegacyParser::countToken(std::string_view what, int64_t max) {
  const size_t at = s_.pos();
  const int64_t n = s_.integer(what);
  if (n < 0 || n > max) s_.fail(at, std::string(what) + " " + std::to_string(n) + " is out of range");
  return size_t(n);
}

Located VtkLegacyParser::readArray(size_t count, const VtkType& t, std::string_view what, bool integral,
                                   bool keepPositions, bool requireFinite) {
  if (integral && !isIntegral(t.type))
    s_.fail(s_.pos(), std::string(what) + ": expected an integer data type, found " + t.name);
  beginData();
  Located out;
  if (binary_) {
    const size_t size = sampleSize(t.type);
    if (count > s_.remaining() / size)
      s_.failAtByte(s_.pos(), "short binary block: " + std::string(what) + " needs " + std::to_string(count) +
                                  " x " + std::to_string(size) + " bytes, " + std::to_string(s_.remaining()) +
                                  " left");
    out.start = s_.pos();
    out.elemSize = int(size);
    const char* p = s_.bytes(count * size, what);
    out.values.resize(count);
    loadSamples(t.type, reinterpret_cast<const uint8_t*>(p), count, true, out.values.data());
    if (requireFinite)
      for (size_t i = 0; i < count; ++i)
        if (!std::isfinite(out.values[i]))
          s_.failAtByte(out.at(i), std::string(what) + ": non-finite value (NaN or Inf)");
    return out;
  }
  // ASCII: every value needs at least one character and a separator.
  if (count > s_.remaining() / 2 + 1)
    s_.fail(s_.pos(), "file too short for " + std::to_string(count) + " values of " + std::string(what));
  out.values.resize(count);
  if (keepPositions) out.asciiPos.resize(count);
  for (size_t i = 0; i < count; ++i) {
    s_.atEnd();  // skip blanks so the recorded position is the token's
    const size_t at = s_.pos();
    if (keepPositions) out.asciiPos[i] = at;
    out.values[i] = integral ? double(s_.integer(what)) : s_.number(what);
    if (requireFinite && !std::isfinite(out.values[i]))
      s_.fail(at, std::string(what) + ": non-finite value (NaN or Inf)");
  }
  return out;
}

void VtkLegacyParser::readPoints() {
  const size_t n = countToken("point count");
  const size_t tpos = s_.pos();
  const VtkType& t = type(s_.token("point data type"), tpos);
  const Located xyz = readArray(3 * n, t, "POINTS coordinates", false, false, true);
  points_.resize(n);
  for (size_t i = 0; i < n; ++i) points_[i] = {xyz.values[3 * i], xyz.values[3 * i + 1], xyz.values[3 * i + 2]};
  havePoints_ = true;
}

void VtkLegacyParser::readCells(size_t tokenPos) {
  if (haveCells_) s_.fail(tokenPos, "second CELLS section");
  const size_t n = countToken("cell count");
  const size_t size = countToken("CELLS size");
  haveCells_ = true;
  if (equalsIgnoreCase(s_.peekToken(), "OFFSETS")) {
    // VTK 5.x: n offsets (cells + 1) then size connectivity entries.
    s_.token("OFFSETS");
    size_t tpos = s_.pos();
    const Located off = readArray(n, type(s_.token("offsets type"), tpos), "OFFSETS", true, true);
    s_.atEnd();
    tpos = s_.pos();
    if (!equalsIgnoreCase(s_.token("CONNECTIVITY"), "CONNECTIVITY")) s_.fail(tpos, "expected CONNECTIVITY");
    tpos = s_.pos();
    const Located conn = readArray(size, type(s_.token("connectivity type"), tpos), "CONNECTIVITY", true, false);
    if (n == 0 || off.values[0] != 0 || off.values[n - 1] != double(size))
      s_.fail(n ? off.at(0) : tpos, "OFFSETS must start at 0 and end at the connectivity size " + std::to_string(size));
    cellOffsets_.resize(n);
    cellPos_.resize(n ? n - 1 : 0);
    for (size_t i = 0; i < n; ++i) {
      cellOffsets_[i] = asInteger(off.values[i]);
      if (cellOffsets_[i] < 0 || (i > 0 && cellOffsets_[i] < cellOffsets_[i - 1]))
        s_.fail(off.at(i), "OFFSETS must not decrease");
      if (i + 1 < n) cellPos_[i] = off.at(i);
    }
    cellConn_.resize(conn.values.size());
    std::transform(conn.values.begin(), conn.values.end(), cellConn_.begin(), asInteger);
    return;
  }
  // Classic layout: per cell its point count, then its point ids.
  static const VtkType kInt32{"int", SampleType::Int32};
  const Located raw = readArray(size, kInt32, "CELLS", true, true);
  cellOffsets_.assign(1, 0);
  cellPos_.clear();
  cellConn_.clear();
  cellConn_.reserve(size);
  size_t i = 0;
  for (size_t c = 0; c < n; ++c) {
    if (i >= size) s_.fail(raw.at(size ? size - 1 : 0), "CELLS data ends after " + std::to_string(c) + " of " +
                                                             std::to_string(n) + " cells (wrong CELLS size?)");
    const double k = raw.values[i];
    if (k < 0 || size_t(k) > size - i - 1)
      s_.fail(raw.at(i), "cell " + std::to_string(c) + ": point count " + std::to_string(int64_t(k)) +
                             " runs past the CELLS size " + std::to_string(size));
    cellPos_.push_back(raw.at(i));
    for (size_t j = 0; j < size_t(k); ++j) cellConn_.push_back(asInteger(raw.values[i + 1 + j]));
    i += 1 + size_t(k);
    cellOffsets_.push_back(int64_t(cellConn_.size()));
  }
  if (i != size)
    s_.fail(raw.at(i), "CELLS size " + std::to_string(size) + " does not match the " + std::to_string(n) +
                           " cells read (" + std::to_string(i) + " values)");
}

void VtkLegacyParser::readCellTypes() {
  const size_t n = countToken("cell type count");
  static const VtkType kInt32{"int", SampleType::Int32};
  cellTypes_ = readArray(n, kInt32, "CELL_TYPES", true, true);
  haveTypes_ = true;
}

void VtkLegacyParser::addField(const std::string& name, int components, std::vector<double> values, size_t pos,
                               const std::string& sampleType) {
  if (section_ == Section::None) return;  // dataset-level FIELD data describes no points or cells
  RawField f;
  f.field.name = name;
  f.field.location = section_ == Section::Point ? FieldLocation::Vertex : FieldLocation::Cell;
  f.field.components = components;
  f.field.values = std::move(values);
  f.field.sampleType = sampleType;
  f.pos = pos;
  (section_ == Section::Point ? pointFields_ : cellFields_).push_back(std::move(f));
}

void VtkLegacyParser::skipMetadata() {
  // Written by VTK 8+: lines up to the next blank line.
  s_.skipLine();
  while (s_.remaining() > 0) {
    const std::string_view line = s_.restOfLine();
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) return;
  }
}

void VtkLegacyParser::readFieldArrays(bool keep) {
  s_.token("FIELD name");
  const size_t n = countToken("FIELD array count", 1 << 20);
  for (size_t a = 0; a < n; ++a) {
    s_.atEnd();
    const size_t at = s_.pos();
    const std::string name(s_.token("FIELD array name"));
    if (equalsIgnoreCase(name, "NULL_ARRAY")) continue;
    const size_t comps = countToken("FIELD array components", 1 << 16);
    const size_t tuples = countToken("FIELD array tuples");
    const size_t tpos = s_.pos();
    const VtkType& t = type(s_.token("FIELD array type"), tpos);
    if (comps == 0) s_.fail(at, "FIELD array '" + name + "' has 0 components");
    if (tuples > std::numeric_limits<size_t>::max() / comps) s_.fail(at, "FIELD array size overflows");
    if (keep && section_ != Section::None && tuples != sectionCount_)
      s_.fail(at, "FIELD array '" + name + "' has " + std::to_string(tuples) + " tuples, expected " +
                      std::to_string(sectionCount_));
    Located v = readArray(comps * tuples, t, "FIELD array '" + name + "'", false, false);
    if (keep) addField(name, int(comps), std::move(v.values), at, sampleTypeName(t.type));
    if (equalsIgnoreCase(s_.peekToken(), "METADATA")) {
      s_.token("METADATA");
      skipMetadata();
    }
  }
}

void VtkLegacyParser::readAttribute(std::string_view kw, size_t kwPos) {
  if (section_ == Section::None && !equalsIgnoreCase(kw, "FIELD"))
    s_.fail(kwPos, std::string(kw) + " outside POINT_DATA / CELL_DATA");
  const std::string where = section_ == Section::Point ? "POINT_DATA" : "CELL_DATA";
  auto typeToken = [&] {
    const size_t p = s_.pos();
    return std::ref(type(s_.token("data type"), p));
  };
  auto readTuples = [&](const std::string& name, int comps, const VtkType& t) {
    if (sampleType_.empty()) sampleType_ = sampleTypeName(t.type);
    Located v = readArray(sectionCount_ * size_t(comps), t, std::string(kw) + " '" + name + "'", false, false);
    addField(name, comps, std::move(v.values), kwPos, sampleTypeName(t.type));
  };
  if (equalsIgnoreCase(kw, "SCALARS")) {
    const auto tok = s_.lineTokens();
    if (tok.size() < 2 || tok.size() > 3) s_.fail(kwPos, "expected 'SCALARS name type [components]'");
    const std::string name(tok[0]);
    const VtkType& t = type(tok[1], kwPos);
    int comps = 1;
    if (tok.size() == 3) {
      comps = std::atoi(std::string(tok[2]).c_str());
      if (comps < 1 || comps > 4) s_.fail(kwPos, "SCALARS components must be 1 to 4, found " + printable(tok[2]));
    }
    if (equalsIgnoreCase(s_.peekToken(), "LOOKUP_TABLE")) {
      s_.token("LOOKUP_TABLE");
      s_.token("lookup table name");
    }
    readTuples(name, comps, t);
  } else if (equalsIgnoreCase(kw, "VECTORS") || equalsIgnoreCase(kw, "NORMALS")) {
    const std::string name(s_.token("name"));
    readTuples(name, 3, typeToken());
  } else if (equalsIgnoreCase(kw, "TENSORS") || equalsIgnoreCase(kw, "TENSORS6")) {
    const std::string name(s_.token("name"));
    readTuples(name, equalsIgnoreCase(kw, "TENSORS") ? 9 : 6, typeToken());
  } else if (equalsIgnoreCase(kw, "TEXTURE_COORDINATES")) {
    const std::string name(s_.token("name"));
    const size_t at = s_.pos();
    const int64_t dim = s_.integer("texture dimension");
    if (dim < 1 || dim > 3) s_.fail(at, "texture dimension must be 1 to 3");
    readTuples(name, int(dim), typeToken());
  } else if (equalsIgnoreCase(kw, "GLOBAL_IDS") || equalsIgnoreCase(kw, "PEDIGREE_IDS")) {
    const std::string name(s_.token("name"));
    readTuples(name, 1, typeToken());
  } else if (equalsIgnoreCase(kw, "COLOR_SCALARS")) {
    // ASCII: floats in [0, 1]; BINARY: unsigned chars.
    const std::string name(s_.token("name"));
    const size_t at = s_.pos();
    const int64_t comps = s_.integer("colour components");
    if (comps < 1 || comps > 4) s_.fail(at, "COLOR_SCALARS components must be 1 to 4");
    static const VtkType kUChar{"unsigned_char", SampleType::UInt8}, kFloat{"float", SampleType::Float32};
    Located v = readArray(sectionCount_ * size_t(comps), binary_ ? kUChar : kFloat, "COLOR_SCALARS", false, false);
    if (binary_)
      for (double& x : v.values) x /= 255.0;
    addField(name, int(comps), std::move(v.values), kwPos, "");
  } else if (equalsIgnoreCase(kw, "LOOKUP_TABLE")) {
    // A colour table for SCALARS, not data on the mesh: read past it.
    s_.token("lookup table name");
    const size_t n = countToken("lookup table size");
    static const VtkType kUChar{"unsigned_char", SampleType::UInt8}, kFloat{"float", SampleType::Float32};
    readArray(4 * n, binary_ ? kUChar : kFloat, "LOOKUP_TABLE", false, false);
  } else if (equalsIgnoreCase(kw, "FIELD")) {
    readFieldArrays(true);
  } else {
    s_.fail(kwPos, "unknown keyword " + printable(kw) + " in " + where);
  }
}

GridData VtkLegacyParser::parse() {
  const std::string_view header = s_.restOfLine();
  if (header.size() < 14 || !equalsIgnoreCase(header.substr(0, 14), "# vtk DataFile"))
    s_.failAtLine(0, "not a VTK legacy file: expected '# vtk DataFile Version x.x' on line 1");
  if (s_.remaining() == 0) s_.failAtLine(s_.pos(), "unexpected end of file; expected a title line");
  s_.restOfLine();  // title
  size_t at = s_.pos();
  const std::string_view enc = s_.token("ASCII or BINARY");
  if (equalsIgnoreCase(enc, "BINARY"))
    binary_ = true;
  else if (!equalsIgnoreCase(enc, "ASCII"))
    s_.failAtLine(at, "expected ASCII or BINARY, found " + printable(enc));
  if (binary_) s_.useByteOffsets();

  s_.atEnd();
  at = s_.pos();
  if (!equalsIgnoreCase(s_.token("DATASET"), "DATASET")) s_.fail(at, "expected DATASET");
  at = s_.pos();
  const std::string_view ds = s_.token("dataset type");
  if (equalsIgnoreCase(ds, "UNSTRUCTURED_GRID"))
    dataset_ = Dataset::Unstructured;
  else if (equalsIgnoreCase(ds, "STRUCTURED_GRID"))
    dataset_ = Dataset::StructuredGrid;
  else if (equalsIgnoreCase(ds, "STRUCTURED_POINTS"))
    dataset_ = Dataset::StructuredPoints;
  else if (equalsIgnoreCase(ds, "RECTILINEAR_GRID"))
    dataset_ = Dataset::Rectilinear;
  else
    s_.fail(at, "dataset " + printable(ds) +
                    " has no volume cells (expected UNSTRUCTURED_GRID, STRUCTURED_GRID, STRUCTURED_POINTS or "
                    "RECTILINEAR_GRID)");

  while (!s_.atEnd()) {
    const size_t kwPos = s_.pos();
    const std::string kw(s_.token("keyword"));
    auto vec3 = [&](std::string_view what) {
      glm::dvec3 v;
      for (int i = 0; i < 3; ++i) {
        const size_t p = s_.pos();
        v[i] = s_.number(what);
        if (!std::isfinite(v[i])) s_.fail(p, std::string(what) + ": non-finite value");
      }
      return v;
    };
    if (equalsIgnoreCase(kw, "POINT_DATA") || equalsIgnoreCase(kw, "CELL_DATA")) {
      section_ = equalsIgnoreCase(kw, "POINT_DATA") ? Section::Point : Section::Cell;
      sectionCount_ = countToken("attribute count");
      sections_.push_back({section_, sectionCount_, kwPos});
    } else if (section_ != Section::None) {
      readAttribute(kw, kwPos);
    } else if (equalsIgnoreCase(kw, "POINTS") && dataset_ != Dataset::StructuredPoints &&
               dataset_ != Dataset::Rectilinear) {
      if (havePoints_) s_.fail(kwPos, "second POINTS section");
      readPoints();
    } else if (equalsIgnoreCase(kw, "CELLS") && dataset_ == Dataset::Unstructured) {
      readCells(kwPos);
    } else if (equalsIgnoreCase(kw, "CELL_TYPES") && dataset_ == Dataset::Unstructured) {
      readCellTypes();
    } else if (equalsIgnoreCase(kw, "DIMENSIONS") && dataset_ != Dataset::Unstructured) {
      dimsPos_ = kwPos;
      for (int i = 0; i < 3; ++i) dims_[size_t(i)] = int64_t(countToken("dimension"));
      if (double(dims_[0]) * double(dims_[1]) * double(dims_[2]) > double(std::numeric_limits<int32_t>::max()))
        s_.fail(kwPos, "DIMENSIONS give too many points for 32-bit indices");
      haveDims_ = true;
    } else if (equalsIgnoreCase(kw, "ORIGIN") && dataset_ == Dataset::StructuredPoints) {
      origin_ = vec3("ORIGIN");
    } else if ((equalsIgnoreCase(kw, "SPACING") || equalsIgnoreCase(kw, "ASPECT_RATIO")) &&
               dataset_ == Dataset::StructuredPoints) {
      spacingPos_ = kwPos;
      spacing_ = vec3(kw);
    } else if (dataset_ == Dataset::Rectilinear && kw.size() == 13 &&
               equalsIgnoreCase(kw.substr(1), "_COORDINATES") && (kw[0] | 0x20) >= 'x' && (kw[0] | 0x20) <= 'z') {
      const int axis = (kw[0] | 0x20) - 'x';
      const size_t n = countToken("coordinate count");
      const size_t tpos = s_.pos();
      axes_[size_t(axis)] = readArray(n, type(s_.token("coordinate type"), tpos), kw, false, true, true);
      haveAxis_[size_t(axis)] = true;
    } else if (equalsIgnoreCase(kw, "FIELD")) {
      readFieldArrays(false);
    } else if (equalsIgnoreCase(kw, "METADATA")) {
      skipMetadata();
    } else {
      s_.fail(kwPos, "unexpected keyword " + printable(kw) + " in DATASET " + std::string(ds));
    }
  }
  return build();
}

GridData VtkLegacyParser::build() {
  if (dataset_ == Dataset::StructuredPoints || dataset_ == Dataset::Rectilinear) return buildLattice();
  TetMesh mesh;
  MeshDiagnostics& diag = mesh.diagnostics;
  std::vector<int64_t> tetSource;
  size_t sourceCells = 0;
  const size_t end = s_.size();

  if (dataset_ == Dataset::Unstructured) {
    if (!havePoints_) s_.fail(end, "no POINTS section");
    if (!haveCells_ || !haveTypes_) s_.fail(end, "UNSTRUCTURED_GRID needs CELLS and CELL_TYPES");
    sourceCells = cellOffsets_.size() - 1;
    if (cellTypes_.values.size() != sourceCells)
      s_.fail(cellTypes_.values.empty() ? end : cellTypes_.at(0),
              "CELL_TYPES has " + std::to_string(cellTypes_.values.size()) + " entries, CELLS has " +
                  std::to_string(sourceCells) + " cells");
    mesh.points = std::move(points_);
    const int64_t np = int64_t(mesh.points.size());
    std::vector<int32_t> ids;
    for (size_t c = 0; c < sourceCells; ++c) {
      const int64_t t = asInteger(cellTypes_.values[c]);
      const char* name = vtkCellName(t);
      if (!name)
        s_.fail(cellTypes_.at(c), "cell " + std::to_string(c) + ": unsupported cell type " + std::to_string(t) +
                                      " (volume cells must be tetra 10, voxel 11, hexahedron 12, wedge 13 or "
                                      "pyramid 14; 1-9 are skipped)");
      ++diag.source_cells[name];
      const int64_t b = cellOffsets_[c], e = cellOffsets_[c + 1];
      ids.clear();
      for (int64_t i = b; i < e; ++i) {
        if (cellConn_[size_t(i)] < 0 || cellConn_[size_t(i)] >= np)
          s_.fail(cellPos_[c], "cell " + std::to_string(c) + ": point index " + std::to_string(cellConn_[size_t(i)]) +
                                   " out of range [0, " + std::to_string(np) + ")");
        ids.push_back(int32_t(cellConn_[size_t(i)]));
      }
      if (t < 10) {
        ++diag.skipped_cells;
        continue;
      }
      const CellType ct = static_cast<CellType>(t);
      if (int(ids.size()) != cellVertexCount(ct))
        s_.fail(cellPos_[c], "cell " + std::to_string(c) + ": a " + name + " needs " +
                                 std::to_string(cellVertexCount(ct)) + " points, has " + std::to_string(ids.size()));
      const int added = appendCellAsTets(ct, ids, mesh.points, mesh.tets, diag);
      tetSource.insert(tetSource.end(), size_t(added), int64_t(c));
    }
  } else {
    if (!haveDims_) s_.fail(end, "no DIMENSIONS");
    const int64_t np = dims_[0] * dims_[1] * dims_[2];
    if (!havePoints_) s_.fail(end, "no POINTS section");
    if (np != int64_t(points_.size()))
      s_.fail(dimsPos_, "DIMENSIONS give " + std::to_string(np) + " points, POINTS has " +
                            std::to_string(points_.size()));
    mesh.points = std::move(points_);
    if (dims_[0] < 2 || dims_[1] < 2 || dims_[2] < 2)
      s_.fail(dimsPos_, "DIMENSIONS " + std::to_string(dims_[0]) + " " + std::to_string(dims_[1]) + " " +
                            std::to_string(dims_[2]) + " describe no volume cells (each must be at least 2)");
    sourceCells = size_t((dims_[0] - 1) * (dims_[1] - 1) * (dims_[2] - 1));
    diag.source_cells["hexahedron"] += int64_t(sourceCells);
    appendStructuredGridAsTets({int(dims_[0]), int(dims_[1]), int(dims_[2])}, mesh.points, {}, mesh.tets, diag,
                               tetSource);
  }
  if (int64_t(sourceCells) == diag.skipped_cells)
    s_.fail(end, "no volume cells (tetra, voxel, hexahedron, wedge or pyramid) in the file");
  if (diag.skipped_cells > 0)
    diag.notes.push_back("skipped " + std::to_string(diag.skipped_cells) + " non-volume cells");
  for (MeshField& f : takeFields(mesh.points.size(), sourceCells))
    mesh.fields.push_back(f.location == FieldLocation::Vertex ? std::move(f) : cellFieldPerTet(f, tetSource));
  return mesh;
}

RegularGrid VtkLegacyParser::buildLattice() {
  const size_t end = s_.size();
  if (!haveDims_) s_.fail(end, "no DIMENSIONS");
  if (dims_[0] < 2 || dims_[1] < 2 || dims_[2] < 2)
    s_.fail(dimsPos_, "DIMENSIONS " + std::to_string(dims_[0]) + " " + std::to_string(dims_[1]) + " " +
                          std::to_string(dims_[2]) + " describe no volume cells (each must be at least 2)");
  const int64_t np = dims_[0] * dims_[1] * dims_[2];
  // Refuse lattices far larger than the file could hold data for.
  if (np > std::max<int64_t>(int64_t(s_.size()), int64_t(1) << 24))
    s_.fail(dimsPos_, "DIMENSIONS give " + std::to_string(np) + " points, more than a file of " +
                          std::to_string(s_.size()) + " bytes can describe");
  RegularGrid grid;
  const std::string file = s_.name();
  for (size_t a = 0; a < 3; ++a) {
    grid.dims[a] = int(dims_[a]);
    const std::string axis(1, char('X' + a));
    if (dataset_ == Dataset::Rectilinear) {
      if (!haveAxis_[a]) s_.fail(end, axis + "_COORDINATES missing");
      if (int64_t(axes_[a].values.size()) != dims_[a])
        s_.fail(axes_[a].start, axis + "_COORDINATES has " + std::to_string(axes_[a].values.size()) +
                                    " values, DIMENSIONS say " + std::to_string(dims_[a]));
      setLatticeAxis(grid, int(a), axes_[a].values, file, s_.place(axes_[a].at(0)));
    } else {
      setLatticeAxis(grid, int(a), equallySpaced(grid.dims[a], spacing_[int(a)]), file, s_.place(spacingPos_));
    }
  }
  if (dataset_ == Dataset::StructuredPoints) grid.origin = origin_;
  grid.rectilinear = dataset_ == Dataset::Rectilinear;
  grid.sampleType = sampleType_;
  grid.fields = takeFields(size_t(np), size_t(grid.cellCount()));
  validateGrid(grid, file);
  return grid;
}

std::vector<MeshField> VtkLegacyParser::takeFields(size_t points, size_t sourceCells) {
  for (const SectionHeader& h : sections_) {
    const bool point = h.section == Section::Point;
    const size_t expected = point ? points : sourceCells;
    if (h.count != expected)
      s_.fail(h.pos, std::string(point ? "POINT_DATA " : "CELL_DATA ") + std::to_string(h.count) + " for " +
                         std::to_string(expected) + (point ? " points" : " cells"));
  }
  std::vector<MeshField> fields;
  for (RawField& f : pointFields_) {
    if (f.field.values.size() != points * size_t(f.field.components))
      s_.fail(f.pos, "POINT_DATA '" + f.field.name + "' has " +
                         std::to_string(f.field.values.size() / size_t(f.field.components)) + " values for " +
                         std::to_string(points) + " points");
    fields.push_back(std::move(f.field));
  }
  for (RawField& f : cellFields_) {
    const size_t nc = size_t(f.field.components);
    if (f.field.values.size() != sourceCells * nc)
      s_.fail(f.pos, "CELL_DATA '" + f.field.name + "' has " + std::to_string(f.field.values.size() / nc) +
                         " values for " + std::to_string(sourceCells) + " cells");
    fields.push_back(std::move(f.field));
  }
  return fields;
}

}  // namespace

GridData readVtkLegacy(const std::filesystem::path& file) { return VtkLegacyParser(file).parse(); }

}  // namespace vkvr
