// readPlot3d on files this test writes in every layout variant (known
// contents, closed-form volumes and derived values), on truncated and
// corrupted variants, and on the real NASA/VTK data with the counts and
// ranges verified independently in ../shared/data/*/PROVENANCE.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "mesh/derived_fields.h"
#include "mesh/readers.h"
#include "mesh/tet_mesh.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

struct Layout {
  bool big, markers, multigrid, iblank, float64;
};

std::string layoutName(const Layout& l) {
  return std::string(l.big ? "Big" : "Little") + (l.markers ? "Markers" : "Stream") + (l.multigrid ? "Multi" : "Single") +
         (l.iblank ? "Iblank" : "") + (l.float64 ? "F64" : "F32");
}

// Grid g: an affine image x = A (i, j, k) + offset of the integer lattice, so
// each hex is a parallelepiped of volume det(A) = 6 and splits into 6 tets.
struct TestGrid {
  std::array<int, 3> dims;
  glm::dvec3 offset;
  size_t points() const { return size_t(dims[0]) * dims[1] * dims[2]; }
  size_t cells() const { return size_t(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1); }
  glm::dvec3 point(size_t id) const {
    const double i = double(id % dims[0]), j = double((id / dims[0]) % dims[1]), k = double(id / (dims[0] * dims[1]));
    return offset + glm::dvec3(i + 0.25 * j, 2.0 * j, 3.0 * k + 0.5 * i);
  }
  // iblank: 0 at the first point (one cell blanked), -1 (fringe) at the last.
  int32_t iblank(size_t id) const { return id == 0 ? 0 : id + 1 == points() ? -1 : 1; }
};
constexpr double kHexVolume = 6.0;

// The conserved state at point id of grid g, built from a chosen primitive
// state so every derived quantity has a closed form.
struct Primitive {
  double rho, p;
  glm::dvec3 v;
};
Primitive primitive(size_t g, size_t id) {
  const double s = double(id) + 10.0 * double(g);
  return {1.0 + 0.125 * s, (1.0 / 1.4) * (1.0 + 0.0625 * s), glm::dvec3(0.5, -0.25 + 0.03125 * s, 0.125)};
}
ConservedState conserved(const Primitive& w, double gamma) {
  return {w.rho, w.rho * w.v, w.p / (gamma - 1.0) + 0.5 * w.rho * glm::dot(w.v, w.v)};
}

class Writer {
 public:
  explicit Writer(const Layout& l) : l_(l) {}
  std::vector<uint8_t> bytes;

  template <typename T>
  void put(T v) {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, &v, sizeof(T));
    if (l_.big != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
    bytes.insert(bytes.end(), raw, raw + sizeof(T));
  }
  void real(double v) {
    if (l_.float64) put<double>(v);
    else put<float>(float(v));
  }
  // Fortran unformatted: a record is its byte length, the data, the length.
  template <typename F>
  void record(size_t length, F body) {
    if (l_.markers) put<int32_t>(int32_t(length));
    const size_t start = bytes.size();
    body();
    EXPECT_EQ(bytes.size() - start, length);
    if (l_.markers) put<int32_t>(int32_t(length));
  }
  void dims(const std::vector<TestGrid>& grids) {
    if (l_.multigrid) record(4, [&] { put<int32_t>(int32_t(grids.size())); });
    record(12 * grids.size(), [&] {
      for (const TestGrid& g : grids)
        for (int d : g.dims) put<int32_t>(d);
    });
  }
  size_t realSize() const { return l_.float64 ? 8 : 4; }

 private:
  Layout l_;
};

std::vector<TestGrid> gridsFor(const Layout& l) {
  std::vector<TestGrid> grids{{{3, 2, 2}, {0, 0, 0}}};
  if (l.multigrid) grids.push_back({{2, 3, 4}, {10, 0, 0}});
  return grids;
}

std::vector<uint8_t> gridFile(const Layout& l, const std::vector<TestGrid>& grids) {
  Writer w(l);
  w.dims(grids);
  for (const TestGrid& g : grids) {
    const size_t n = g.points();
    w.record(n * (3 * w.realSize() + (l.iblank ? 4 : 0)), [&] {
      for (int a = 0; a < 3; ++a)
        for (size_t i = 0; i < n; ++i) w.real(g.point(i)[a]);
      if (l.iblank)
        for (size_t i = 0; i < n; ++i) w.put<int32_t>(g.iblank(i));
    });
  }
  return w.bytes;
}

std::vector<uint8_t> solutionFile(const Layout& l, const std::vector<TestGrid>& grids, double gamma) {
  Writer w(l);
  w.dims(grids);
  for (size_t g = 0; g < grids.size(); ++g) {
    const size_t n = grids[g].points();
    w.record(4 * w.realSize(), [&] {
      for (double v : {2.5, 0.5, 1e6, 3.0 + double(g)}) w.real(v);
    });
    w.record(5 * n * w.realSize(), [&] {
      std::vector<ConservedState> q(n);
      for (size_t i = 0; i < n; ++i) q[i] = conserved(primitive(g, i), gamma);
      for (size_t i = 0; i < n; ++i) w.real(q[i].density);
      for (int c = 0; c < 3; ++c)
        for (size_t i = 0; i < n; ++i) w.real(q[i].momentum[c]);
      for (size_t i = 0; i < n; ++i) w.real(q[i].energy);
    });
  }
  return w.bytes;
}

fs::path writeTemp(const std::string& name, const std::vector<uint8_t>& bytes) {
  const fs::path dir = fs::temp_directory_path() / ("vkvr_plot3d_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  return p;
}

double meshVolume(const TetMesh& m) {
  double v = 0;
  for (const auto& t : m.tets) v += signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
  return v;
}

const MeshField& field(const TetMesh& m, const std::string& name) {
  const MeshField* f = m.findField(name);
  EXPECT_NE(f, nullptr) << name;
  static const MeshField empty;
  return f ? *f : empty;
}

// Expects readPlot3d to throw InputError naming `file` at `where`.
template <typename F>
void expectInputError(F read, const fs::path& file, const std::string& where) {
  try {
    read();
    ADD_FAILURE() << "no InputError for " << file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string()) << e.what();
    if (!where.empty()) {
      EXPECT_EQ(e.where(), where) << e.what();
    }
  }
}

class Plot3dLayoutTest : public ::testing::TestWithParam<Layout> {};

TEST_P(Plot3dLayoutTest, ReadsKnownGridAndSolution) {
  const Layout l = GetParam();
  const auto grids = gridsFor(l);
  const double gamma = 1.4;
  const fs::path xyz = writeTemp(layoutName(l) + ".xyz", gridFile(l, grids));
  const fs::path q = writeTemp(layoutName(l) + ".q", solutionFile(l, grids, gamma));
  const TetMesh m = readPlot3d(xyz, q, {});

  // Points: every grid, in order, at the written coordinates.
  size_t n = 0, cells = 0;
  for (const auto& g : grids) n += g.points(), cells += g.cells();
  ASSERT_EQ(m.points.size(), n);
  const double tol = l.float64 ? 0.0 : 1e-6;
  size_t base = 0;
  for (const auto& g : grids) {
    for (size_t i = 0; i < g.points(); ++i)
      for (int a = 0; a < 3; ++a) ASSERT_NEAR(m.points[base + i][a], g.point(i)[a], tol * 16) << i;
    base += g.points();
  }
  // Tets: 6 per kept hex, none degenerate; iblank = 0 at each grid's first
  // point removes exactly its one cell (i, j, k) = (0, 0, 0); -1 is kept.
  const size_t blankedCells = l.iblank ? grids.size() : 0;
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), int64_t(cells));
  EXPECT_EQ(m.diagnostics.blanked_points, l.iblank ? int64_t(grids.size()) : 0);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 0);
  EXPECT_EQ(m.tets.size(), 6 * (cells - blankedCells));
  EXPECT_NEAR(meshVolume(m), kHexVolume * double(cells - blankedCells), 1e-5 * double(cells));
  // Grids are not connected: no tet mixes two grids' points.
  for (const auto& t : m.tets) {
    const bool first = size_t(t[0]) < grids[0].points();
    for (int32_t v : t) EXPECT_EQ(size_t(v) < grids[0].points(), first);
  }
  if (l.iblank) {
    const MeshField& ib = field(m, "iblank");
    ASSERT_EQ(ib.values.size(), n);
    EXPECT_EQ(std::count(ib.values.begin(), ib.values.end(), 0.0), std::ptrdiff_t(grids.size()));
    EXPECT_EQ(std::count(ib.values.begin(), ib.values.end(), -1.0), std::ptrdiff_t(grids.size()));
  } else {
    EXPECT_EQ(m.findField("iblank"), nullptr);
  }

  // Solution and derived fields against the primitive state they came from.
  const MeshField& rho = field(m, "density");
  const MeshField& mom = field(m, "momentum");
  const MeshField& vel = field(m, "velocity");
  ASSERT_EQ(rho.values.size(), n);
  ASSERT_EQ(mom.components, 3);
  ASSERT_EQ(vel.values.size(), 3 * n);
  const double rtol = l.float64 ? 1e-12 : 1e-5;
  base = 0;
  for (size_t g = 0; g < grids.size(); ++g) {
    for (size_t i = 0; i < grids[g].points(); ++i) {
      const Primitive w = primitive(g, i);
      const size_t k = base + i;
      const double speed = glm::length(w.v);
      auto near = [&](const char* name, double expected) {
        EXPECT_NEAR(field(m, name).values[k], expected, rtol * (1 + std::abs(expected))) << name << " at " << k;
      };
      near("density", w.rho);
      near("pressure", w.p);
      near("velocity_magnitude", speed);
      near("temperature", w.p / w.rho);
      near("mach", speed / std::sqrt(gamma * w.p / w.rho));
      near("enthalpy", gamma / (gamma - 1) * w.p / w.rho);
      near("entropy", std::log(gamma * w.p / std::pow(w.rho, gamma)) / (gamma - 1));
      near("kinetic_energy", 0.5 * speed * speed);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(vel.values[3 * k + size_t(c)], w.v[c], rtol) << k;
    }
    base += grids[g].points();
  }
  // The freestream header is kept in the notes.
  const auto& notes = m.diagnostics.notes;
  EXPECT_NE(std::find_if(notes.begin(), notes.end(),
                         [](const std::string& s) { return s.find("fsmach = 2.5") != std::string::npos; }),
            notes.end());
}

std::vector<Layout> allLayouts() {
  std::vector<Layout> out;
  for (int b = 0; b < 32; ++b) out.push_back({bool(b & 1), bool(b & 2), bool(b & 4), bool(b & 8), bool(b & 16)});
  return out;
}
INSTANTIATE_TEST_SUITE_P(AllLayouts, Plot3dLayoutTest, ::testing::ValuesIn(allLayouts()),
                         [](const auto& info) { return layoutName(info.param); });

const Layout kBigStream{true, false, false, false, false};

TEST(Plot3dReader, GridWithoutSolutionHasNoFields) {
  const fs::path xyz = writeTemp("nosol.xyz", gridFile(kBigStream, gridsFor(kBigStream)));
  const TetMesh m = readPlot3d(xyz, {}, {});
  EXPECT_EQ(m.points.size(), 12u);
  EXPECT_EQ(m.tets.size(), 12u);
  EXPECT_TRUE(m.fields.empty());
}

TEST(Plot3dReader, TrailingZeroPaddingIsAcceptedAndNoted) {
  const auto grids = gridsFor(kBigStream);
  std::vector<uint8_t> xyz = gridFile(kBigStream, grids), q = solutionFile(kBigStream, grids, 1.4);
  xyz.insert(xyz.end(), 500, 0);
  q.insert(q.end(), 484, 0);
  const TetMesh m = readPlot3d(writeTemp("pad.xyz", xyz), writeTemp("pad.q", q), {});
  EXPECT_EQ(m.tets.size(), 12u);
  const auto& notes = m.diagnostics.notes;
  EXPECT_NE(std::find(notes.begin(), notes.end(), "PLOT3D solution: 484 trailing zero bytes ignored"), notes.end());
  EXPECT_NE(std::find(notes.begin(), notes.end(), "PLOT3D grid: 500 trailing zero bytes ignored"), notes.end());
}

TEST(Plot3dReader, OptionsOverrideDetectionAndAreValidated) {
  const Layout ib{true, false, false, true, false};
  const auto grids = gridsFor(ib);
  const fs::path xyz = writeTemp("opt.xyz", gridFile(ib, grids));
  EXPECT_EQ(readPlot3d(xyz, {}, {{"iblank", "yes"}, {"multigrid", "no"}}).tets.size(), 6u);
  // Forcing the wrong layout leaves no reading that fits.
  expectInputError([&] { readPlot3d(xyz, {}, {{"iblank", "no"}}); }, xyz, "");
  expectInputError([&] { readPlot3d(xyz, {}, {{"multigrid", "yes"}}); }, xyz, "");
  expectInputError([&] { readPlot3d(xyz, {}, {{"iblank", "maybe"}}); }, xyz, "reader option 'iblank'");
  expectInputError([&] { readPlot3d(xyz, {}, {{"precision", "float"}}); }, xyz, "reader option 'precision'");
  expectInputError([&] { readPlot3d(xyz, {}, {{"gamma", "1"}}); }, xyz, "reader option 'gamma'");
}

// 28 bytes that are both a 1x1x1 single grid with iblank and a one-grid
// multigrid file without: detection refuses to guess; the options decide.
TEST(Plot3dReader, AmbiguousLayoutNeedsAnOption) {
  Writer w(kBigStream);
  for (int32_t v : {1, 1, 1, 1}) w.put<int32_t>(v);
  for (float v : {2.0f, 3.0f, 4.0f}) w.put<float>(v);
  const fs::path p = writeTemp("ambiguous.xyz", w.bytes);
  try {
    readPlot3d(p, {}, {});
    ADD_FAILURE() << "ambiguity not reported";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ambiguous"), std::string::npos) << e.what();
  }
  const TetMesh multi = readPlot3d(p, {}, {{"multigrid", "yes"}});
  ASSERT_EQ(multi.points.size(), 1u);
  EXPECT_EQ(multi.points[0], glm::dvec3(2, 3, 4));
  EXPECT_EQ(readPlot3d(p, {}, {{"multigrid", "no"}}).findField("iblank")->values.size(), 1u);
}

TEST(Plot3dReader, GammaOptionChangesPressure) {
  const auto grids = gridsFor(kBigStream);
  const double gamma = 1.67;
  const Layout l{true, false, false, false, true};
  const TetMesh m = readPlot3d(writeTemp("g.xyz", gridFile(l, grids)), writeTemp("g.q", solutionFile(l, grids, gamma)),
                               {{"gamma", "1.67"}});
  EXPECT_NEAR(field(m, "pressure").values[5], primitive(0, 5).p, 1e-12);
}

TEST(Plot3dReader, TruncatedGridNamesFileAndEndByte) {
  for (const Layout& l : {kBigStream, Layout{false, true, true, true, true}}) {
    const std::vector<uint8_t> full = gridFile(l, gridsFor(l));
    for (size_t cut : {size_t(2), size_t(13), full.size() / 2, full.size() - 1}) {
      const std::vector<uint8_t> part(full.begin(), full.begin() + std::ptrdiff_t(cut));
      const fs::path p = writeTemp("trunc.xyz", part);
      // The reading that explains the most runs out of data at the end.
      expectInputError([&] { readPlot3d(p, {}, {}); }, p, "byte " + std::to_string(cut));
    }
  }
}

TEST(Plot3dReader, TruncatedSolutionNamesFileAndEndByte) {
  const auto grids = gridsFor(kBigStream);
  const fs::path xyz = writeTemp("ts.xyz", gridFile(kBigStream, grids));
  std::vector<uint8_t> q = solutionFile(kBigStream, grids, 1.4);
  q.erase(q.end() - 7, q.end());
  const fs::path qp = writeTemp("ts.q", q);
  expectInputError([&] { readPlot3d(xyz, qp, {}); }, qp, "byte " + std::to_string(q.size()));
}

TEST(Plot3dReader, CorruptRecordMarkerNamesItsByte) {
  const Layout l{true, true, false, false, false};
  std::vector<uint8_t> xyz = gridFile(l, gridsFor(l));
  // The marker after the coordinate record: the last 4 bytes.
  const size_t at = xyz.size() - 4;
  xyz[at + 3] ^= 0x10;
  const fs::path p = writeTemp("marker.xyz", xyz);
  expectInputError([&] { readPlot3d(p, {}, {}); }, p, "byte " + std::to_string(at));
}

TEST(Plot3dReader, ImplausibleDimensionsAreRejected) {
  std::vector<uint8_t> xyz = gridFile(kBigStream, gridsFor(kBigStream));
  xyz[4] = 0x80;  // j dimension becomes negative in big-endian, huge in little-endian
  const fs::path p = writeTemp("dims.xyz", xyz);
  expectInputError([&] { readPlot3d(p, {}, {}); }, p, "");
}

TEST(Plot3dReader, NonFiniteCoordinateNamesItsByte) {
  const Layout l{false, false, false, false, true};
  std::vector<uint8_t> xyz = gridFile(l, gridsFor(l));
  const size_t at = 12 + 8 * 12 + 8 * 5;  // y of point 5
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(xyz.data() + at, &nan, 8);
  const fs::path p = writeTemp("nan.xyz", xyz);
  expectInputError([&] { readPlot3d(p, {}, {}); }, p, "byte " + std::to_string(at));
}

TEST(Plot3dReader, TrailingGarbageAndMismatchedSolutionAreRejected) {
  const auto grids = gridsFor(kBigStream);
  std::vector<uint8_t> xyz = gridFile(kBigStream, grids);
  const fs::path good = writeTemp("good.xyz", xyz);
  xyz.push_back(7);
  const fs::path bad = writeTemp("garbage.xyz", xyz);
  expectInputError([&] { readPlot3d(bad, {}, {}); }, bad, "");
  const std::vector<TestGrid> other{{{3, 3, 2}, {0, 0, 0}}};
  const fs::path q = writeTemp("other.q", solutionFile(kBigStream, other, 1.4));
  expectInputError([&] { readPlot3d(good, q, {}); }, q, "");
  const fs::path missing = good.parent_path() / "missing.q";
  expectInputError([&] { readPlot3d(good, missing, {}); }, missing, "");
}

// ---- Against VTK's vtkMultiBlockPLOT3DReader (tests/data/plot3d) ----------

nlohmann::json vtkReference() {
  std::ifstream in(fs::path(VKVR_TEST_DATA) / "plot3d/vtk_reference.json");
  return nlohmann::json::parse(in);
}

const std::map<std::string, std::string> kVtkFunctionNames{
    {"Pressure", "pressure"}, {"Temperature", "temperature"}, {"Enthalpy", "enthalpy"},
    {"KineticEnergy", "kinetic_energy"}, {"VelocityMagnitude", "velocity_magnitude"},
    {"Entropy", "entropy"}, {"MachNumber", "mach"},
    {"Density", "density"}, {"Momentum", "momentum"}, {"StagnationEnergy", "energy"}, {"IBlank", "iblank"}};

// VTK is told each file's layout; vkvr detects it, and must read the same.
class Plot3dVtkReferenceTest : public ::testing::TestWithParam<std::string> {};

TEST_P(Plot3dVtkReferenceTest, MatchesVtk) {
  const std::string name = GetParam();
  const nlohmann::json grids = vtkReference()["small"][name];
  const fs::path dir = fs::path(VKVR_TEST_DATA) / "plot3d";
  const TetMesh m = readPlot3d(dir / (name + ".xyz"), dir / (name + ".q"), {});
  const double tol = name.find("f64") != std::string::npos ? 1e-12 : 2e-6;
  size_t base = 0, expectedTets = 0;
  for (size_t g = 0; g < grids.size(); ++g) {
    const auto dims = grids[g]["dims"].get<std::array<int, 3>>();
    const size_t n = size_t(dims[0]) * dims[1] * dims[2];
    const auto points = grids[g]["points"].get<std::vector<double>>();
    for (size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a) ASSERT_EQ(m.points[base + i][a], points[3 * i + size_t(a)]) << i;
    for (const auto& [vtkName, ours] : kVtkFunctionNames) {
      if (!grids[g].contains(vtkName)) continue;
      const MeshField& f = field(m, ours);
      const auto& expected = grids[g][vtkName];
      ASSERT_EQ(expected.size(), n * size_t(f.components)) << vtkName;
      for (size_t k = 0; k < expected.size(); ++k) {
        const double mine = f.values[base * size_t(f.components) + k];
        if (expected[k].is_null()) EXPECT_TRUE(std::isnan(mine)) << vtkName << " " << k;
        else EXPECT_NEAR(mine, expected[k].get<double>(), tol * (1 + std::abs(mine))) << vtkName << " " << k;
      }
    }
    // The cells VTK hides for IBLANK = 0 are exactly those vkvr drops. A
    // kept hex's tets all have its (i, j, k) corner, its smallest id, as apex.
    const auto hidden = grids[g]["hidden_cells"].get<std::set<size_t>>();
    const size_t cells = size_t(dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1);
    std::set<size_t> kept;
    for (const auto& t : m.tets) {
      const size_t lo = size_t(*std::min_element(t.begin(), t.end()));
      if (lo < base || lo >= base + n) continue;
      const size_t local = lo - base, i = local % size_t(dims[0]), j = local / size_t(dims[0]) % size_t(dims[1]),
                   k = local / size_t(dims[0] * dims[1]);
      kept.insert(i + size_t(dims[0] - 1) * (j + size_t(dims[1] - 1) * k));
    }
    for (size_t c = 0; c < cells; ++c) EXPECT_EQ(kept.count(c) == 0, hidden.count(c) == 1) << "grid " << g << " cell " << c;
    expectedTets += 6 * (cells - hidden.size());
    base += n;
  }
  EXPECT_EQ(m.points.size(), base);
  EXPECT_EQ(m.tets.size(), expectedTets);
}

INSTANTIATE_TEST_SUITE_P(VtkReader, Plot3dVtkReferenceTest, ::testing::Values("multi_le_markers_iblank", "single_be_f64"));

// ---- Real data (../shared/data) --------------------------------------------

fs::path sharedData(const std::string& rel) { return fs::path(VKVR_SHARED_DATA) / rel; }

std::pair<double, double> range(const MeshField& f, int component = 0) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (size_t i = size_t(component); i < f.values.size(); i += size_t(f.components)) {
    lo = std::min(lo, f.values[i]);
    hi = std::max(hi, f.values[i]);
  }
  return {lo, hi};
}

// Volume enclosed by a structured block's six boundary faces by the
// divergence theorem, each boundary quad cut along the diagonal through its
// smallest point index (the lexicographically first corner), as the
// conforming split does. Equals the tet volume iff the split is conforming
// inside and agrees with this rule on the boundary.
double blockBoundaryVolume(const std::vector<glm::dvec3>& p, std::array<int, 3> d) {
  auto id = [&](int i, int j, int k) { return size_t(i) + size_t(d[0]) * (size_t(j) + size_t(d[1]) * size_t(k)); };
  double v6 = 0;
  // Quad a-b-c-d with outward normal by the right-hand rule, a its smallest id.
  auto quad = [&](size_t a, size_t b, size_t c, size_t e) {
    v6 += glm::dot(p[a], glm::cross(p[b], p[c])) + glm::dot(p[a], glm::cross(p[c], p[e]));
  };
  for (int j = 0; j + 1 < d[1]; ++j)
    for (int k = 0; k + 1 < d[2]; ++k) {
      quad(id(0, j, k), id(0, j, k + 1), id(0, j + 1, k + 1), id(0, j + 1, k));                          // i = 0
      const int i = d[0] - 1;
      quad(id(i, j, k), id(i, j + 1, k), id(i, j + 1, k + 1), id(i, j, k + 1));                          // i = max
    }
  for (int i = 0; i + 1 < d[0]; ++i)
    for (int k = 0; k + 1 < d[2]; ++k) {
      quad(id(i, 0, k), id(i + 1, 0, k), id(i + 1, 0, k + 1), id(i, 0, k + 1));                          // j = 0
      const int j = d[1] - 1;
      quad(id(i, j, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j, k));                          // j = max
    }
  for (int i = 0; i + 1 < d[0]; ++i)
    for (int j = 0; j + 1 < d[1]; ++j) {
      quad(id(i, j, 0), id(i, j + 1, 0), id(i + 1, j + 1, 0), id(i + 1, j, 0));                          // k = 0
      const int k = d[2] - 1;
      quad(id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k));                          // k = max
    }
  return std::abs(v6) / 6.0;  // the grid may be left-handed
}

// A finer, diagonal-free estimate: each hex as 24 tets from its centroid to
// the face centroids (exact for planar faces; differs from any 6-tet split by
// the faces' non-planarity only).
double fineHexVolume(const std::vector<glm::dvec3>& p, std::array<int, 3> d) {
  auto id = [&](int i, int j, int k) { return size_t(i) + size_t(d[0]) * (size_t(j) + size_t(d[1]) * size_t(k)); };
  static const int faces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  double total = 0;
  for (int k = 0; k + 1 < d[2]; ++k)
    for (int j = 0; j + 1 < d[1]; ++j)
      for (int i = 0; i + 1 < d[0]; ++i) {
        const glm::dvec3 c[8] = {p[id(i, j, k)],     p[id(i + 1, j, k)],     p[id(i + 1, j + 1, k)],
                                 p[id(i, j + 1, k)], p[id(i, j, k + 1)],     p[id(i + 1, j, k + 1)],
                                 p[id(i + 1, j + 1, k + 1)], p[id(i, j + 1, k + 1)]};
        glm::dvec3 centre(0.0);
        for (const auto& q : c) centre += q / 8.0;
        for (const auto& f : faces) {
          const glm::dvec3 fc = (c[f[0]] + c[f[1]] + c[f[2]] + c[f[3]]) / 4.0;
          for (int e = 0; e < 4; ++e)  // outward face: (a, b, fc) seen from outside, centre inside
            total += signedVolume(c[f[e]], c[f[(e + 1) % 4]], fc, centre);
        }
      }
  return std::abs(total);  // the grid may be left-handed
}

// Hexes with two or more coincident corners (these must lose tets).
int64_t collapsedHexes(const std::vector<glm::dvec3>& p, std::array<int, 3> d) {
  auto id = [&](int i, int j, int k) { return size_t(i) + size_t(d[0]) * (size_t(j) + size_t(d[1]) * size_t(k)); };
  int64_t count = 0;
  for (int k = 0; k + 1 < d[2]; ++k)
    for (int j = 0; j + 1 < d[1]; ++j)
      for (int i = 0; i + 1 < d[0]; ++i) {
        const size_t c[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                             id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        bool collapsed = false;
        for (int a = 0; a < 8; ++a)
          for (int b = a + 1; b < 8; ++b) collapsed = collapsed || p[c[a]] == p[c[b]];
        count += collapsed;
      }
  return count;
}

void expectRange(const MeshField& f, double lo, double hi, double tol, int component = 0) {
  const auto [a, b] = range(f, component);
  EXPECT_NEAR(a, lo, tol) << f.name;
  EXPECT_NEAR(b, hi, tol) << f.name;
}

void expectPositiveTets(const TetMesh& m) {
  for (const auto& t : m.tets)
    ASSERT_GT(signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]), 0.0);
}

TEST(Plot3dRealData, BluntFin) {
  const fs::path xyz = sharedData("bluntfin_plot3d/bluntfinxyz.bin"), q = sharedData("bluntfin_plot3d/bluntfinq.bin");
  if (!fs::exists(xyz)) GTEST_SKIP() << "no shared data at " << xyz;
  const TetMesh m = readPlot3d(xyz, q, {});
  const std::array<int, 3> dims{40, 32, 32};
  ASSERT_EQ(m.points.size(), 40960u);
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), 37479);
  EXPECT_EQ(m.diagnostics.blanked_points, 0);
  // The grid line (i, 0, 0) = (i, 1, 0), i = 1..39, is collapsed: 39 hexes
  // have a collapsed edge (PROVENANCE's 38 counts the zero Jacobian at one
  // corner only) and each loses the tets on that edge.
  EXPECT_EQ(collapsedHexes(m.points, dims), 39);
  EXPECT_EQ(m.diagnostics.degenerate_cells, 39);
  EXPECT_GT(m.diagnostics.degenerate_tets, 0);
  EXPECT_EQ(int64_t(m.tets.size()), 6 * 37479 - m.diagnostics.degenerate_tets);
  expectPositiveTets(m);
  const double v = meshVolume(m);
  EXPECT_NEAR(v, blockBoundaryVolume(m.points, dims), 1e-9 * v);
  EXPECT_NEAR(v, fineHexVolume(m.points, dims), 1e-5 * v);
  expectRange(field(m, "density"), 0.1926, 4.9775, 1e-4);
  expectRange(field(m, "energy"), 0.768957, 25.161, 1e-3);
  expectRange(field(m, "momentum"), -2.1835, 5.7903, 1e-4, 0);
  expectRange(field(m, "velocity_magnitude"), 0.0, 3.12293, 1e-5);
  expectRange(field(m, "pressure"), 0.259548, 10.0127, 1e-4);
  const auto& notes = m.diagnostics.notes;
  EXPECT_NE(std::find(notes.begin(), notes.end(), "PLOT3D solution: 484 trailing zero bytes ignored"), notes.end());
  EXPECT_NE(std::find(notes.begin(), notes.end(),
                      "PLOT3D grid: big-endian, no record markers, single grid, float32, 1 grid(s)"),
            notes.end());
  // Every derived function against VTK's at sampled points and over the grid.
  const nlohmann::json ref = vtkReference()["bluntfin"];
  const auto sample = ref["sample"].get<std::vector<size_t>>();
  for (const auto& [vtkName, ours] : kVtkFunctionNames) {
    if (!ref.contains(vtkName)) continue;
    const MeshField& f = field(m, ours);
    const auto expected = ref[vtkName].get<std::vector<double>>();
    for (size_t k = 0; k < sample.size(); ++k)
      EXPECT_NEAR(f.values[sample[k]], expected[k], 2e-6 * (1 + std::abs(expected[k]))) << vtkName << " " << sample[k];
    const auto r = ref[vtkName + "_range"].get<std::array<double, 2>>();
    expectRange(f, r[0], r[1], 2e-6 * (1 + std::abs(r[1])));
  }
}

TEST(Plot3dRealData, Combustor) {
  const fs::path xyz = sharedData("combustor_plot3d/combxyz.bin"), q = sharedData("combustor_plot3d/combq.bin");
  if (!fs::exists(xyz)) GTEST_SKIP() << "no shared data at " << xyz;
  const TetMesh m = readPlot3d(xyz, q, {});
  const std::array<int, 3> dims{57, 33, 25};
  ASSERT_EQ(m.points.size(), 47025u);
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), 43008);
  EXPECT_EQ(collapsedHexes(m.points, dims), 0);
  EXPECT_EQ(int64_t(m.tets.size()), 6 * 43008 - m.diagnostics.degenerate_tets);
  expectPositiveTets(m);
  const double v = meshVolume(m);
  EXPECT_NEAR(v, blockBoundaryVolume(m.points, dims), 1e-9 * v);
  EXPECT_NEAR(v, fineHexVolume(m.points, dims), 1e-5 * v);
  expectRange(field(m, "density"), 0.197813, 0.710419, 1e-6);
  expectRange(field(m, "velocity_magnitude"), 0.0, 1528.94, 1e-2);
  // Energy is all 0 in this file: pressure <= 0, so Mach is undefined (NaN).
  expectRange(field(m, "energy"), 0.0, 0.0, 0.0);
  EXPECT_LE(range(field(m, "pressure")).second, 0.0);
  const auto& mach = field(m, "mach").values;
  EXPECT_TRUE(std::all_of(mach.begin(), mach.end(), [](double x) { return std::isnan(x); }));
}

TEST(Plot3dRealData, LoxPostKeepsNegativeIblankFringePoints) {
  const fs::path xyz = sharedData("lox_post_plot3d/postxyz.bin"), q = sharedData("lox_post_plot3d/postq.bin");
  if (!fs::exists(xyz)) GTEST_SKIP() << "no shared data at " << xyz;
  const TetMesh m = readPlot3d(xyz, q, {});
  const std::array<int, 3> dims{38, 76, 38};
  ASSERT_EQ(m.points.size(), 109744u);
  EXPECT_EQ(m.diagnostics.source_cells.at("hexahedron"), 102675);
  // IBLANK is 1 or -1 (4,332 seam points, interpolated): none is a hole.
  const MeshField& ib = field(m, "iblank");
  EXPECT_EQ(std::count(ib.values.begin(), ib.values.end(), -1.0), 4332);
  EXPECT_EQ(std::count(ib.values.begin(), ib.values.end(), 1.0), 105412);
  EXPECT_EQ(m.diagnostics.blanked_points, 0);
  EXPECT_EQ(m.diagnostics.degenerate_tets, 0);
  EXPECT_EQ(m.tets.size(), 6u * 102675u);
  expectPositiveTets(m);
  // The O-grid's seam faces (j = 0 and j = 75 coincide) cancel in the
  // boundary integral.
  const double v = meshVolume(m);
  EXPECT_NEAR(v, blockBoundaryVolume(m.points, dims), 1e-9 * v);
  EXPECT_NEAR(v, fineHexVolume(m.points, dims), 1e-5 * v);
  expectRange(field(m, "density"), 1.0, 1.0, 1e-6);
  expectRange(field(m, "velocity_magnitude"), 0.0, 1.39144, 1e-5);
  expectRange(field(m, "pressure"), -0.216618, 1.75833, 1e-5);
  const auto& notes = m.diagnostics.notes;
  EXPECT_NE(std::find(notes.begin(), notes.end(),
                      "PLOT3D iblank: 4332 points < 0 (overset fringe, interpolated) kept; only iblank = 0 is blanked"),
            notes.end());
}

}  // namespace
}  // namespace vkvr
