// readVtu on files this test writes in every encoding (ascii, base64 binary
// with UInt32/UInt64 headers, zlib blocks compressed here with compress2,
// appended raw and base64, both byte orders), on truncated and corrupted
// variants, and on the VTK post.vtk mesh rewritten as .vtu.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <zlib.h>

#include "mesh/readers.h"
#include "mesh/tet_mesh.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

struct Array {
  std::string name, type;  // VTK type name
  int components = 1;
  std::vector<double> values;
};

struct Piece {
  std::vector<double> points;  // xyz
  std::vector<int64_t> connectivity, offsets;
  std::vector<int> types;
  std::vector<Array> pointData, cellData;
  std::string pointType = "Float64";
  std::string connectivityType = "Int64";
};

struct Encoding {
  std::string name;
  std::string format;   // ascii | binary | appended
  bool header64 = false;
  bool big = false;
  bool zlib = false;
  bool appendedBase64 = false;
  bool contiguousBase64 = false;  // header and data in one base64 stream
  size_t blockSize = 32768;
};

std::string base64(const std::vector<uint8_t>& in) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < in.size(); i += 3) {
    const uint32_t b = uint32_t(in[i]) << 16 | (i + 1 < in.size() ? uint32_t(in[i + 1]) << 8 : 0) |
                       (i + 2 < in.size() ? uint32_t(in[i + 2]) : 0);
    out += abc[b >> 18 & 63];
    out += abc[b >> 12 & 63];
    out += i + 1 < in.size() ? abc[b >> 6 & 63] : '=';
    out += i + 2 < in.size() ? abc[b & 63] : '=';
  }
  return out;
}

class VtuWriter {
 public:
  explicit VtuWriter(Encoding e) : e_(std::move(e)) {}

  std::string write(const std::vector<Piece>& pieces) {
    std::ostringstream s;
    s << "<?xml version=\"1.0\"?>\n<!-- written by vtu_reader_test -->\n";
    s << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" << (e_.big ? "BigEndian" : "LittleEndian")
      << "\" header_type=\"" << (e_.header64 ? "UInt64" : "UInt32") << "\""
      << (e_.zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") << ">\n<UnstructuredGrid>\n";
    for (const Piece& p : pieces) {
      s << "<Piece NumberOfPoints=\"" << p.points.size() / 3 << "\" NumberOfCells=\"" << p.types.size() << "\">\n";
      s << "<PointData>\n";
      for (const Array& a : p.pointData) s << dataArray(a);
      s << "</PointData>\n<CellData>\n";
      for (const Array& a : p.cellData) s << dataArray(a);
      s << "</CellData>\n<Points>\n" << dataArray({"Points", p.pointType, 3, p.points}) << "</Points>\n<Cells>\n";
      s << dataArray({"connectivity", p.connectivityType, 1, {p.connectivity.begin(), p.connectivity.end()}});
      s << dataArray({"offsets", "Int32", 1, {p.offsets.begin(), p.offsets.end()}});
      s << dataArray({"types", "UInt8", 1, {p.types.begin(), p.types.end()}});
      s << "</Cells>\n</Piece>\n";
    }
    s << "</UnstructuredGrid>\n";
    if (e_.format == "appended")
      s << "<AppendedData encoding=\"" << (e_.appendedBase64 ? "base64" : "raw") << "\">\n   _" << appended_
        << "\n</AppendedData>\n";
    s << "</VTKFile>\n";
    return s.str();
  }

 private:
  template <typename T>
  void put(std::vector<uint8_t>& out, T v) const {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (e_.big != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
    out.insert(out.end(), raw, raw + sizeof(T));
  }
  void header(std::vector<uint8_t>& out, uint64_t v) const {
    if (e_.header64) put<uint64_t>(out, v);
    else put<uint32_t>(out, uint32_t(v));
  }
  std::vector<uint8_t> bytes(const Array& a) const {
    std::vector<uint8_t> out;
    for (double v : a.values) {
      if (a.type == "Float64") put<double>(out, v);
      else if (a.type == "Float32") put<float>(out, float(v));
      else if (a.type == "Int64") put<int64_t>(out, int64_t(v));
      else if (a.type == "Int32") put<int32_t>(out, int32_t(v));
      else if (a.type == "UInt8") put<uint8_t>(out, uint8_t(v));
      else if (a.type == "Int16") put<int16_t>(out, int16_t(v));
      else ADD_FAILURE() << a.type;
    }
    return out;
  }
  // (header, data) as VTK lays them out.
  std::pair<std::vector<uint8_t>, std::vector<uint8_t>> payload(const Array& a) const {
    const std::vector<uint8_t> raw = bytes(a);
    std::vector<uint8_t> head, data;
    if (!e_.zlib) {
      header(head, raw.size());
      return {head, raw};
    }
    const size_t nblocks = (raw.size() + e_.blockSize - 1) / e_.blockSize;
    std::vector<uint64_t> sizes;
    for (size_t b = 0; b < nblocks; ++b) {
      const size_t len = std::min(e_.blockSize, raw.size() - b * e_.blockSize);
      uLongf clen = compressBound(uLong(len));
      std::vector<uint8_t> c(clen);
      EXPECT_EQ(compress2(c.data(), &clen, raw.data() + b * e_.blockSize, uLong(len), 6), Z_OK);
      data.insert(data.end(), c.begin(), c.begin() + std::ptrdiff_t(clen));
      sizes.push_back(clen);
    }
    header(head, nblocks);
    header(head, e_.blockSize);
    header(head, nblocks == 0 ? 0 : raw.size() - (nblocks - 1) * e_.blockSize);
    for (uint64_t s : sizes) header(head, s);
    return {head, data};
  }
  std::string dataArray(const Array& a) {
    std::ostringstream s;
    s << "<DataArray type=\"" << a.type << "\" Name=\"" << a.name << "\" NumberOfComponents=\"" << a.components
      << "\" format=\"" << e_.format << "\"";
    if (e_.format == "ascii") {
      s << ">\n";
      s.precision(17);
      for (double v : a.values) s << v << ' ';
      s << "\n</DataArray>\n";
      return s.str();
    }
    const auto [head, data] = payload(a);
    std::vector<uint8_t> all = head;
    all.insert(all.end(), data.begin(), data.end());
    const std::string encoded = e_.contiguousBase64 ? base64(all) : base64(head) + base64(data);
    if (e_.format == "binary") {
      s << ">\n" << encoded << "\n</DataArray>\n";
    } else {
      s << " offset=\"" << appended_.size() << "\"/>\n";
      appended_ += e_.appendedBase64 ? encoded : std::string(all.begin(), all.end());
    }
    return s.str();
  }

  Encoding e_;
  std::string appended_;
};

// A hexahedron (the unit cube), a wedge sharing its x = 1 face, a pyramid on
// its z = 1 face and a separate tetrahedron: 6 + 3 + 2 + 1 tets, volume
// 1 + 1/2 + 1/6 + 1/6. All cells in VTK's valid orientation.
Piece mixedPiece(glm::dvec3 shift = glm::dvec3(0.0)) {
  Piece p;
  const std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0},     {0, 1, 0}, {0, 0, 1},
                                    {1, 0, 1}, {1, 1, 1}, {0, 1, 1},     {2, 0, 0}, {2, 0, 1},
                                    {0.5, 0.5, 1.5},      {3, 0, 0},     {4, 0, 0}, {3, 1, 0}, {3, 0, 1}};
  Array temp{"temperature", "Float64", 1, {}}, vel{"velocity", "Float32", 3, {}};
  for (const auto& q : pts) {
    const glm::dvec3 x = q + shift;
    p.points.insert(p.points.end(), {x.x, x.y, x.z});
    temp.values.push_back(x.x + 2 * x.y + 3 * x.z);
    vel.values.insert(vel.values.end(), {x.x, -x.y, 2 * x.z});
  }
  p.connectivity = {0, 1, 2, 3, 4, 5, 6, 7, /*wedge*/ 1, 2, 8, 5, 6, 9, /*pyramid*/ 4, 5, 6, 7, 10, 11, 12, 13, 14};
  p.offsets = {8, 14, 19, 23};
  p.types = {12, 13, 14, 10};
  p.pointData = {temp, vel};
  p.cellData = {{"material", "Int32", 1, {7, 8, 9, 10}}, {"pair", "Int16", 2, {1, -1, 2, -2, 3, -3, 4, -4}}};
  return p;
}
constexpr double kMixedVolume = 1.0 + 0.5 + 1.0 / 6 + 1.0 / 6;
const std::vector<int> kTetsPerCell{6, 3, 2, 1};

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("vkvr_vtu_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

double meshVolume(const TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets) v += signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
  return v;
}

void expectMixedMesh(const TetMesh& m, int copies) {
  ASSERT_EQ(m.points.size(), 15u * size_t(copies));
  ASSERT_EQ(m.tets.size(), 12u * size_t(copies));
  EXPECT_NEAR(meshVolume(m), kMixedVolume * copies, 1e-12);
  for (const auto& t : m.tets)
    EXPECT_GT(signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), 0.0);
  EXPECT_EQ(m.diagnostics.inverted_cells, 0);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 0);
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), copies);
  EXPECT_EQ(m.diagnostics.source_cells.at("wedge"), copies);
  EXPECT_EQ(m.diagnostics.source_cells.at("pyramid"), copies);
  EXPECT_EQ(m.diagnostics.source_cells.at("tetra"), copies);
  // Conforming: the hex-wedge and hex-pyramid quads are split alike on both
  // sides, so only the outer faces are boundary: hex 4 quads, wedge 2
  // triangles + 2 quads, pyramid 4 triangles, tet 4 triangles.
  const TetTopology topo = buildTopology(m);
  EXPECT_EQ(topo.boundary.size(), 22u * size_t(copies));
  EXPECT_EQ(topo.nonmanifold_faces, 0);
  // Point data as written (Float32 velocity values are exact here).
  const MeshField* temp = m.findField("temperature");
  const MeshField* vel = m.findField("velocity");
  ASSERT_TRUE(temp && vel);
  EXPECT_EQ(vel->components, 3);
  for (size_t i = 0; i < m.points.size(); ++i) {
    const glm::dvec3 x = m.points[i];
    EXPECT_DOUBLE_EQ(temp->values[i], x.x + 2 * x.y + 3 * x.z);
    EXPECT_DOUBLE_EQ(vel->values[3 * i + 1], -x.y);
    EXPECT_DOUBLE_EQ(vel->values[3 * i + 2], 2 * x.z);
  }
  // Cell data follows the split: each tet carries its source cell's value.
  const MeshField* mat = m.findField("material");
  const MeshField* pair = m.findField("pair");
  ASSERT_TRUE(mat && pair);
  EXPECT_EQ(mat->location, FieldLocation::Cell);
  std::vector<double> expected, expectedPair;
  for (int c = 0; c < copies; ++c)
    for (size_t cell = 0; cell < 4; ++cell)
      for (int k = 0; k < kTetsPerCell[cell]; ++k) {
        expected.push_back(7.0 + double(cell));
        expectedPair.insert(expectedPair.end(), {1.0 + double(cell), -1.0 - double(cell)});
      }
  EXPECT_EQ(mat->values, expected);
  EXPECT_EQ(pair->values, expectedPair);
}

std::vector<Encoding> allEncodings() {
  return {
      {"Ascii", "ascii"},
      {"Base64", "binary"},
      {"Base64UInt64BigContiguous", "binary", true, true, false, false, true},
      {"Base64ZlibBlocks", "binary", false, false, true, false, false, 32},
      {"Base64ZlibUInt64Big", "binary", true, true, true},
      {"Base64ZlibContiguous", "binary", false, false, true, false, true, 40},
      {"AppendedRaw", "appended"},
      {"AppendedRawZlibUInt64Big", "appended", true, true, true, false, false, 48},
      {"AppendedBase64", "appended", false, false, false, true},
      {"AppendedBase64ZlibBig", "appended", false, true, true, true, false, 64},
  };
}

class VtuEncodingTest : public ::testing::TestWithParam<Encoding> {};

TEST_P(VtuEncodingTest, ReadsMixedCellsWithFields) {
  const Encoding e = GetParam();
  Piece p = mixedPiece();
  if (e.header64) p.pointType = "Float32", p.connectivityType = "Int32";
  const fs::path file = writeTemp(e.name + ".vtu", VtuWriter(e).write({p}));
  expectMixedMesh(readVtu(file), 1);
}

TEST_P(VtuEncodingTest, EveryTruncationIsAnInputError) {
  const Encoding e = GetParam();
  const std::string full = VtuWriter(e).write({mixedPiece()});
  // Prefixes short of the closing tag, ~150 of them (each is a file write).
  const size_t step = std::max<size_t>(1, full.size() / 150);
  for (size_t cut = 0; cut + 12 < full.size(); cut += step) {
    const fs::path file = writeTemp(e.name + "_cut.vtu", full.substr(0, cut));
    try {
      readVtu(file);
      ADD_FAILURE() << "no error at cut " << cut;
    } catch (const InputError& err) {
      EXPECT_EQ(err.file(), file.string());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllEncodings, VtuEncodingTest, ::testing::ValuesIn(allEncodings()),
                         [](const auto& info) { return info.param.name; });

TEST(VtuReader, MultiplePiecesAreConcatenated) {
  const fs::path file = writeTemp("pieces.vtu", VtuWriter({"", "binary"}).write({mixedPiece(), mixedPiece({0, 5, 0})}));
  const TetMesh m = readVtu(file);
  expectMixedMesh(m, 2);
  for (size_t t = 12; t < 24; ++t)
    for (int32_t v : m.tets[t]) EXPECT_GE(v, 15);
}

TEST(VtuReader, LowerDimensionalCellsAreSkippedAndCounted) {
  Piece p = mixedPiece();
  p.connectivity.insert(p.connectivity.end(), {0, 1, 2, 3, 4});
  p.offsets.insert(p.offsets.end(), {26, 28});
  p.types.insert(p.types.end(), {5, 3});  // triangle, line
  for (Array& a : p.cellData) a.values.insert(a.values.end(), size_t(2 * a.components), 0.0);
  const TetMesh m = readVtu(writeTemp("flat.vtu", VtuWriter({"", "ascii"}).write({p})));
  EXPECT_EQ(m.tets.size(), 12u);
  EXPECT_EQ(m.diagnostics.skipped_cells, 2);
  EXPECT_EQ(m.diagnostics.source_cells.at("triangle"), 1);
  EXPECT_EQ(m.findField("material")->values.size(), 12u);
}

// Files written by VTK's own vtkXMLUnstructuredGridWriter (tests/data/vtu/
// make_vtu.py): the same mesh, so the same expectations.
class VtuWrittenByVtkTest : public ::testing::TestWithParam<std::string> {};

TEST_P(VtuWrittenByVtkTest, ReadsMixedCellsWithFields) {
  expectMixedMesh(readVtu(fs::path(VKVR_TEST_DATA) / "vtu" / GetParam()), 1);
}

INSTANTIATE_TEST_SUITE_P(VtkWriter, VtuWrittenByVtkTest,
                         ::testing::Values("mixed_ascii.vtu", "mixed_binary.vtu", "mixed_binary_zlib_blocks.vtu",
                                           "mixed_appended_raw.vtu", "mixed_appended_raw_zlib_uint64_big.vtu",
                                           "mixed_appended_base64_zlib.vtu"),
                         [](const auto& info) {
                           std::string n = info.param.substr(6, info.param.size() - 10);
                           std::replace(n.begin(), n.end(), '_', 'X');
                           return n;
                         });

// ---- Corrupt files -----------------------------------------------------------

template <typename F>
InputError expectInputError(F read, const fs::path& file) {
  try {
    read();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    return e;
  }
  ADD_FAILURE() << "no InputError for " << file;
  return InputError("", "", "");
}

InputError readCorrupt(const std::string& name, const std::string& text) {
  const fs::path file = writeTemp(name, text);
  return expectInputError([&] { readVtu(file); }, file);
}

std::string replaceFirst(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(VtuCorrupt, InvalidBase64CharacterNamesItsByte) {
  std::string text = VtuWriter({"", "binary"}).write({mixedPiece()});
  const size_t points = text.find("Name=\"Points\"");
  const size_t at = text.find('\n', points) + 5;
  text[at] = '*';
  EXPECT_EQ(readCorrupt("b64char.vtu", text).where(), "byte " + std::to_string(at));
}

TEST(VtuCorrupt, TruncatedBase64InsideAnArray) {
  std::string text = VtuWriter({"", "binary"}).write({mixedPiece()});
  const size_t points = text.find("Name=\"Points\"");
  const size_t begin = text.find('\n', points) + 1, end = text.find('\n', begin);
  text.erase(begin + (end - begin) / 2, (end - begin) / 2);  // half the array, then </DataArray>
  const InputError e = readCorrupt("b64short.vtu", text);
  EXPECT_NE(std::string(e.what()).find("Points"), std::string::npos) << e.what();
}

TEST(VtuCorrupt, CorruptZlibBlockIsAnInputError) {
  Encoding e{"", "appended", false, false, true};
  std::string text = VtuWriter(e).write({mixedPiece()});
  // First array of the appended data: its header (4 blocks... ) then deflate
  // data; flip bytes well inside the first compressed block.
  const size_t data = text.find('_', text.find("<AppendedData")) + 1;
  for (size_t k = 20; k < 28; ++k) text[data + k] = char(text[data + k] ^ 0x5a);
  const InputError err = readCorrupt("zlib.vtu", text);
  EXPECT_NE(std::string(err.what()).find("zlib"), std::string::npos) << err.what();
}

TEST(VtuCorrupt, ImplausibleHeadersAreRefusedBeforeAllocation) {
  std::string text = VtuWriter({"", "appended"}).write({mixedPiece()});
  const size_t data = text.find('_', text.find("<AppendedData")) + 1;
  text.replace(data, 4, std::string("\xf0\xff\xff\x7f", 4));  // first array claims ~2 GB
  readCorrupt("huge.vtu", text);
  std::string z = VtuWriter({"", "appended", false, false, true}).write({mixedPiece()});
  const size_t zd = z.find('_', z.find("<AppendedData")) + 1;
  z.replace(zd, 4, std::string("\xff\xff\xff\x0f", 4));  // 268M blocks
  readCorrupt("blocks.vtu", z);
}

TEST(VtuCorrupt, BadCellsAndCountsNameThePlace) {
  const std::string ascii = VtuWriter({"", "ascii"}).write({mixedPiece()});
  Piece p = mixedPiece();
  p.connectivity[20] = 15;  // the tet's vertex out of range
  EXPECT_EQ(readCorrupt("range.vtu", VtuWriter({"", "ascii"}).write({p})).where(), "cell 3");
  p = mixedPiece();
  p.types[1] = 42;  // polyhedron
  EXPECT_EQ(readCorrupt("type.vtu", VtuWriter({"", "ascii"}).write({p})).where(), "cell 1");
  p = mixedPiece();
  p.offsets = {8, 13, 19, 23};  // wedge with 5 vertices
  EXPECT_EQ(readCorrupt("count.vtu", VtuWriter({"", "ascii"}).write({p})).where(), "cell 1");
  p = mixedPiece();
  p.offsets = {8, 19, 14, 23};
  readCorrupt("offsets.vtu", VtuWriter({"", "ascii"}).write({p}));
  readCorrupt("npts.vtu", replaceFirst(ascii, "NumberOfPoints=\"15\"", "NumberOfPoints=\"16\""));
  readCorrupt("nan.vtu", replaceFirst(ascii, "0.5 0.5 1.5", "0.5 nan 1.5"));
  readCorrupt("word.vtu", replaceFirst(ascii, "0.5 0.5 1.5", "0.5 x 1.5"));
  readCorrupt("comps.vtu", replaceFirst(ascii, "Name=\"Points\" NumberOfComponents=\"3\"",
                                        "Name=\"Points\" NumberOfComponents=\"2\""));
  readCorrupt("dtype.vtu", replaceFirst(ascii, "type=\"Float64\" Name=\"Points\"", "type=\"String\" Name=\"Points\""));
  readCorrupt("lz4.vtu", replaceFirst(ascii, "header_type=\"UInt32\"",
                                      "header_type=\"UInt32\" compressor=\"vtkLZ4DataCompressor\""));
  readCorrupt("grid.vtu", replaceFirst(ascii, "type=\"UnstructuredGrid\"", "type=\"PolyData\""));
  readCorrupt("close.vtu", replaceFirst(ascii, "</Points>", "</Pointz>"));
  readCorrupt("attr.vtu", replaceFirst(ascii, "NumberOfCells=\"4\"", "NumberOfCells=4"));
  readCorrupt("missing.vtu", replaceFirst(ascii, "Name=\"offsets\"", "Name=\"offs\""));
  const fs::path absent = writeTemp("x", "").parent_path() / "absent.vtu";
  expectInputError([&] { readVtu(absent); }, absent);
}

// ---- Real data: post.vtk (VTK legacy BINARY) rewritten as .vtu -------------

TEST(VtuRealData, PostVtkRewrittenAsVtuMatchesTheLegacyReader) {
  const fs::path vtk = fs::path(VKVR_SHARED_DATA) / "lox_post_tets_vtk/post.vtk";
  if (!fs::exists(vtk)) GTEST_SKIP() << "no shared data at " << vtk;
  const TetMesh legacy = toTetMesh(readVtkLegacy(vtk));
  ASSERT_EQ(legacy.points.size(), 2288u);
  ASSERT_EQ(legacy.tets.size(), 8750u);
  const MeshField* pressure = legacy.findField("Pressure");
  ASSERT_NE(pressure, nullptr);

  Piece p;
  for (const auto& x : legacy.points) p.points.insert(p.points.end(), {x.x, x.y, x.z});
  for (const auto& t : legacy.tets) {
    p.connectivity.insert(p.connectivity.end(), t.begin(), t.end());
    p.offsets.push_back(int64_t(p.connectivity.size()));
    p.types.push_back(10);
  }
  p.pointData = {{"Pressure", "Float64", 1, pressure->values}};
  for (const Encoding& e : {Encoding{"zlib", "binary", false, false, true}, Encoding{"raw", "appended", true, true}}) {
    const TetMesh m = readVtu(writeTemp("post_" + e.name + ".vtu", VtuWriter(e).write({p})));
    EXPECT_EQ(m.points, legacy.points);
    EXPECT_EQ(m.tets, legacy.tets);
    const MeshField* f = m.findField("Pressure");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->values, pressure->values);
    const auto [lo, hi] = std::minmax_element(f->values.begin(), f->values.end());
    EXPECT_NEAR(*lo, 0.355368, 1e-6);
    EXPECT_NEAR(*hi, 1.64124, 1e-5);
    EXPECT_EQ(m.diagnostics.source_cells.at("tetra"), 8750);
  }
  // The same mesh as VTK itself writes it (appended raw, zlib, Int64 ids).
  const TetMesh m = readVtu(fs::path(VKVR_TEST_DATA) / "vtu/post_vtk_appended_zlib.vtu");
  EXPECT_EQ(m.points, legacy.points);
  EXPECT_EQ(m.tets, legacy.tets);
  ASSERT_NE(m.findField("Pressure"), nullptr);
  EXPECT_EQ(m.findField("Pressure")->values, pressure->values);
}

}  // namespace
}  // namespace vkvr
