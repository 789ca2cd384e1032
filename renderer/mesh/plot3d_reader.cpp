// PLOT3D binary grid (xyz) and solution (q) files, 3-D, whole (unformatted
// C/Fortran stream) layout.
//
// The format has no magic number, so the layout is detected: every
// combination of {byte order, Fortran record markers, multigrid, iblank,
// float32/float64} is tried, and the one whose dimensions are plausible and
// whose sizes account for the file exactly (trailing zero bytes allowed, e.g.
// the blunt-fin q file's 484) is taken. Two exact fits are an ambiguity the
// user resolves with the options "iblank"/"multigrid". The solution file is
// read with the grid's byte order, record markers and multigrid setting; only
// its precision is detected.
//
// IBLANK: only 0 is a hole. Negative values mark overset fringe points whose
// solution was interpolated from grid |iblank| (the LOx post's j = 0, 74, 75
// seam lines carry -1): their values are valid and their cells are part of the
// domain, so vkvr keeps them, counts them in a note, and stores iblank as a
// vertex field for inspection. Cells touching a 0 point are excluded and the
// points counted in diagnostics.blanked_points.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "mesh/derived_fields.h"
#include "mesh/readers.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

std::vector<uint8_t> readWholeFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open file");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(file.string(), "", "read error");
  return bytes;
}

std::string byteAt(size_t offset) { return "byte " + std::to_string(offset); }

// Reads scalars of a fixed byte order from a byte buffer (bounds checked by
// the layout detection before any value is read).
struct Decoder {
  const std::vector<uint8_t>& bytes;
  bool bigEndian;

  template <typename T>
  T get(size_t offset) const {
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, bytes.data() + offset, sizeof(T));
    if (bigEndian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
    T v;
    std::memcpy(&v, raw, sizeof(T));
    return v;
  }
  double real(size_t offset, int size) const {
    return size == 4 ? double(get<float>(offset)) : get<double>(offset);
  }
};

struct Variant {
  bool bigEndian = true;
  bool markers = false;
  bool multigrid = false;
  bool iblank = false;
  int realSize = 4;

  std::string describe() const {
    return std::string(bigEndian ? "big-endian" : "little-endian") + ", " +
           (markers ? "Fortran record markers" : "no record markers") + ", " +
           (multigrid ? "multigrid" : "single grid") + ", " + (realSize == 4 ? "float32" : "float64") +
           (iblank ? ", iblank" : "");
  }
};

// Where each grid's data lies, once a variant fits.
struct Layout {
  Variant variant;
  std::vector<std::array<int, 3>> dims;
  std::vector<size_t> dataOffset;  // first byte of grid g's x (xyz) or q (solution) values
  std::vector<size_t> headerOffset;  // q files: grid g's fsmach/alpha/re/time
  size_t trailingZeros = 0;
};

// A variant that does not fit: where and why, and how much of the file it
// had explained (the start of the record it failed on) so that the reading
// that got furthest names the error.
struct Misfit {
  size_t offset = 0;
  size_t progress = 0;
  std::string what;
};

// Walks one variant over the file. Records are checked against their Fortran
// markers when the variant has them.
class LayoutWalker {
 public:
  LayoutWalker(const std::vector<uint8_t>& bytes, const Variant& v) : bytes_(bytes), v_(v), dec_{bytes, v.bigEndian} {}

  // Opens a record of `length` bytes; false (with a misfit) if it does not fit.
  bool open(size_t length, const char* what) {
    recordStart_ = pos_;
    if (v_.markers) {
      if (!have(4, what)) return false;
      const uint32_t marker = dec_.get<uint32_t>(pos_);
      if (marker != length) return fail(pos_, std::string("record marker ") + std::to_string(marker) + " before " +
                                                  what + ", expected " + std::to_string(length));
      pos_ += 4;
    }
    return have(length, what);
  }
  bool close(size_t length, const char* what) {
    pos_ += length;
    if (!v_.markers) return true;
    if (!have(4, what)) return false;
    const uint32_t marker = dec_.get<uint32_t>(pos_);
    if (marker != length) return fail(pos_, std::string("record marker ") + std::to_string(marker) + " after " +
                                                what + ", expected " + std::to_string(length));
    pos_ += 4;
    return true;
  }
  bool have(size_t length, const char* what) {
    if (length <= bytes_.size() - pos_) return true;
    return fail(bytes_.size(), "file ends at byte " + std::to_string(bytes_.size()) + " but " + what + " needs " +
                                   std::to_string(length) + " bytes from byte " + std::to_string(pos_) + " (" +
                                   v_.describe() + ")");
  }
  bool fail(size_t offset, std::string what) {
    misfit_ = Misfit{offset, recordStart_, std::move(what)};
    return false;
  }

  // Number of grids and their dimensions (the common header of xyz and q).
  bool readDims(std::vector<std::array<int, 3>>& dims) {
    int32_t ngrid = 1;
    if (v_.multigrid) {
      if (!open(4, "the number of grids")) return false;
      ngrid = dec_.get<int32_t>(pos_);
      // Each grid needs at least its 12 dimension bytes.
      if (ngrid < 1 || size_t(ngrid) > bytes_.size() / 12)
        return fail(pos_, "implausible number of grids " + std::to_string(ngrid));
      if (!close(4, "the number of grids")) return false;
    }
    const size_t length = 12 * size_t(ngrid);
    if (!open(length, "the grid dimensions")) return false;
    dims.resize(size_t(ngrid));
    for (int g = 0; g < ngrid; ++g)
      for (int a = 0; a < 3; ++a) {
        const size_t at = pos_ + 12 * size_t(g) + 4 * size_t(a);
        const int32_t d = dec_.get<int32_t>(at);
        if (d < 1 || size_t(d) > bytes_.size()) return fail(at, "implausible grid dimension " + std::to_string(d));
        dims[size_t(g)][size_t(a)] = d;
      }
    // Bounds the byte counts below far from overflow; the data records then
    // check the dimensions against the file.
    for (const auto& d : dims)
      if (double(d[0]) * d[1] * d[2] > 1e12)
        return fail(pos_, "implausible grid dimensions " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" +
                              std::to_string(d[2]));
    return close(length, "the grid dimensions");
  }

  // The rest of the file after the last record: nothing, or zero padding.
  bool finish(Layout& layout) {
    for (size_t i = pos_; i < bytes_.size(); ++i)
      if (bytes_[i] != 0)
        return fail(pos_, std::to_string(bytes_.size() - pos_) + " unexpected bytes after the last record (" +
                              v_.describe() + ")");
    layout.trailingZeros = bytes_.size() - pos_;
    return true;
  }

  size_t pos() const { return pos_; }
  const Misfit& misfit() const { return misfit_; }

 private:
  const std::vector<uint8_t>& bytes_;
  Variant v_;
  Decoder dec_;
  size_t pos_ = 0;
  size_t recordStart_ = 0;
  Misfit misfit_;
};

size_t pointCount(const std::array<int, 3>& d) { return size_t(d[0]) * size_t(d[1]) * size_t(d[2]); }

std::optional<Layout> fitGrid(const std::vector<uint8_t>& bytes, const Variant& v, Misfit& misfit) {
  LayoutWalker w(bytes, v);
  Layout layout{v, {}, {}, {}, 0};
  bool ok = w.readDims(layout.dims);
  for (size_t g = 0; ok && g < layout.dims.size(); ++g) {
    const size_t n = pointCount(layout.dims[g]);
    const size_t length = n * (3 * size_t(v.realSize) + (v.iblank ? 4 : 0));
    ok = w.open(length, "the grid coordinates");
    layout.dataOffset.push_back(w.pos());
    ok = ok && w.close(length, "the grid coordinates");
  }
  ok = ok && w.finish(layout);
  if (!ok) misfit = w.misfit();
  return ok ? std::optional<Layout>(layout) : std::nullopt;
}

std::optional<Layout> fitSolution(const std::vector<uint8_t>& bytes, const Variant& v,
                                  const std::vector<std::array<int, 3>>& gridDims, Misfit& misfit) {
  LayoutWalker w(bytes, v);
  Layout layout{v, {}, {}, {}, 0};
  bool ok = w.readDims(layout.dims);
  if (ok && layout.dims != gridDims) {
    std::string what = "solution dimensions";
    for (const auto& g : layout.dims)
      what.append(" ").append(std::to_string(g[0])).append("x").append(std::to_string(g[1])).append("x").append(
          std::to_string(g[2]));
    ok = w.fail(0, what.append(" do not match the grid file's"));
  }
  for (size_t g = 0; ok && g < layout.dims.size(); ++g) {
    const size_t header = 4 * size_t(v.realSize);
    ok = w.open(header, "fsmach, alpha, re, time");
    layout.headerOffset.push_back(w.pos());
    ok = ok && w.close(header, "fsmach, alpha, re, time");
    const size_t length = 5 * pointCount(layout.dims[g]) * size_t(v.realSize);
    ok = ok && w.open(length, "the solution values");
    layout.dataOffset.push_back(w.pos());
    ok = ok && w.close(length, "the solution values");
  }
  ok = ok && w.finish(layout);
  if (!ok) misfit = w.misfit();
  return ok ? std::optional<Layout>(layout) : std::nullopt;
}

// Keeps the best fit: an exact one, else the one leaving the most zero
// padding (a reading that consumes more, e.g. with iblank or float64, would
// take part of the padding as data: all-zero iblank, or garbage reals). An
// equal tie between different variants is ambiguous. Remembers the misfit
// that got furthest for the error message.
struct FitChooser {
  std::optional<Layout> best;
  bool ambiguous = false;
  std::string otherFit;
  Misfit furthest;

  void offer(std::optional<Layout> fit, const Misfit& misfit) {
    if (!fit) {
      if (misfit.progress > furthest.progress || furthest.what.empty()) furthest = misfit;
      return;
    }
    auto better = [](const Layout& a, const Layout& b) {
      return (a.trailingZeros == 0) != (b.trailingZeros == 0) ? a.trailingZeros == 0
                                                              : a.trailingZeros > b.trailingZeros;
    };
    if (!best || better(*fit, *best)) {
      best = std::move(fit);
      ambiguous = false;
    } else if (fit->trailingZeros == best->trailingZeros) {
      ambiguous = true;
      otherFit = fit->variant.describe();
    }
  }
};

std::vector<bool> choices(const std::map<std::string, std::string>& options, const std::string& key,
                          const std::filesystem::path& file) {
  auto it = options.find(key);
  const std::string value = it == options.end() ? "auto" : it->second;
  if (value == "auto") return {false, true};
  if (value == "yes") return {true};
  if (value == "no") return {false};
  throw InputError(file.string(), "reader option '" + key + "'", "expected auto, yes or no, got '" + value + "'");
}

Layout detectGridLayout(const std::vector<uint8_t>& bytes, const std::filesystem::path& file,
                        const std::map<std::string, std::string>& options) {
  FitChooser chooser;
  for (bool big : {true, false})
    for (bool markers : {false, true})
      for (bool multigrid : choices(options, "multigrid", file))
        for (bool iblank : choices(options, "iblank", file))
          for (int realSize : {4, 8}) {
            Misfit misfit;
            const Variant v{big, markers, multigrid, iblank, realSize};
            chooser.offer(fitGrid(bytes, v, misfit), misfit);
          }
  if (!chooser.best)
    throw InputError(file.string(), byteAt(chooser.furthest.offset),
                     "not a 3-D PLOT3D grid file of any byte order, record-marker, multigrid, iblank and "
                     "precision combination; the closest reading failed: " +
                         chooser.furthest.what);
  if (chooser.ambiguous)
    throw InputError(file.string(), "byte 0",
                     "ambiguous PLOT3D layout: both '" + chooser.best->variant.describe() + "' and '" +
                         chooser.otherFit + "' fit the file; set the reader options iblank/multigrid");
  return *chooser.best;
}

Layout detectSolutionLayout(const std::vector<uint8_t>& bytes, const std::filesystem::path& file,
                            const Layout& grid) {
  FitChooser chooser;
  for (int realSize : {4, 8}) {
    Variant v = grid.variant;
    v.iblank = false;
    v.realSize = realSize;
    Misfit misfit;
    chooser.offer(fitSolution(bytes, v, grid.dims, misfit), misfit);
  }
  if (!chooser.best)
    throw InputError(file.string(), byteAt(chooser.furthest.offset),
                     "not a PLOT3D solution file for the grid (" + grid.variant.describe() +
                         "): " + chooser.furthest.what);
  return *chooser.best;
}

double parseGamma(const std::map<std::string, std::string>& options, const std::filesystem::path& file) {
  auto it = options.find("gamma");
  if (it == options.end()) return kDefaultGamma;
  size_t used = 0;
  double g = 0;
  try {
    g = std::stod(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != it->second.size() || !(g > 1.0) || !std::isfinite(g))
    throw InputError(file.string(), "reader option 'gamma'", "expected a number > 1, got '" + it->second + "'");
  return g;
}

}  // namespace

TetMesh readPlot3d(const std::filesystem::path& xyzFile, const std::filesystem::path& qFile,
                   const std::map<std::string, std::string>& options) {
  for (const auto& [key, value] : options)
    if (key != "iblank" && key != "multigrid" && key != "gamma")
      throw InputError(xyzFile.string(), "reader option '" + key + "'",
                       "unknown PLOT3D reader option (expected iblank, multigrid, gamma)");
  const double gamma = parseGamma(options, xyzFile);

  const std::vector<uint8_t> xyz = readWholeFile(xyzFile);
  const Layout grid = detectGridLayout(xyz, xyzFile, options);
  const Variant& v = grid.variant;
  const Decoder dec{xyz, v.bigEndian};

  TetMesh mesh;
  MeshDiagnostics& diag = mesh.diagnostics;
  diag.notes.push_back("PLOT3D grid: " + v.describe() + ", " + std::to_string(grid.dims.size()) + " grid(s)");
  if (grid.trailingZeros > 0)
    diag.notes.push_back("PLOT3D grid: " + std::to_string(grid.trailingZeros) + " trailing zero bytes ignored");

  MeshField iblankField{"iblank", FieldLocation::Vertex, 1, {}};
  int64_t fringe = 0;
  for (size_t g = 0; g < grid.dims.size(); ++g) {
    const size_t n = pointCount(grid.dims[g]);
    const size_t rs = size_t(v.realSize);
    const size_t at = grid.dataOffset[g];
    std::vector<glm::dvec3> pts(n);
    for (size_t i = 0; i < n; ++i)
      for (size_t a = 0; a < 3; ++a) {
        const size_t offset = at + (a * n + i) * rs;
        const double c = dec.real(offset, v.realSize);
        if (!std::isfinite(c))
          throw InputError(xyzFile.string(), byteAt(offset),
                           "non-finite coordinate in grid " + std::to_string(g + 1) + " at point " + std::to_string(i));
        pts[i][int(a)] = c;
      }
    std::vector<int32_t> blank;
    if (v.iblank) {
      blank.resize(n);
      for (size_t i = 0; i < n; ++i) {
        blank[i] = dec.get<int32_t>(at + 3 * n * rs + 4 * i);
        if (blank[i] == 0) ++diag.blanked_points;
        if (blank[i] < 0) ++fringe;
        iblankField.values.push_back(blank[i]);
      }
    }
    // Grids are concatenated, not connected: each is split on its own and
    // its tets shifted by the points before it.
    const auto base = int32_t(mesh.points.size());
    const size_t firstTet = mesh.tets.size();
    appendStructuredGridAsTets(grid.dims[g], pts, blank, mesh.tets, diag);
    const auto& d = grid.dims[g];
    diag.source_cells["hexahedron"] += int64_t(std::max(d[0] - 1, 0)) * std::max(d[1] - 1, 0) * std::max(d[2] - 1, 0);
    for (size_t t = firstTet; t < mesh.tets.size(); ++t)
      for (int32_t& id : mesh.tets[t]) id += base;
    mesh.points.insert(mesh.points.end(), pts.begin(), pts.end());
  }
  if (v.iblank) {
    mesh.fields.push_back(std::move(iblankField));
    if (fringe > 0)
      diag.notes.push_back("PLOT3D iblank: " + std::to_string(fringe) +
                           " points < 0 (overset fringe, interpolated) kept; only iblank = 0 is blanked");
  }

  if (qFile.empty()) return mesh;

  const std::vector<uint8_t> q = readWholeFile(qFile);
  const Layout sol = detectSolutionLayout(q, qFile, grid);
  const Decoder qdec{q, sol.variant.bigEndian};
  const int rs = sol.variant.realSize;
  if (sol.trailingZeros > 0)
    diag.notes.push_back("PLOT3D solution: " + std::to_string(sol.trailingZeros) + " trailing zero bytes ignored");
  MeshField density{"density", FieldLocation::Vertex, 1, {}};
  MeshField momentum{"momentum", FieldLocation::Vertex, 3, {}};
  MeshField energy{"energy", FieldLocation::Vertex, 1, {}};
  density.values.reserve(mesh.points.size());
  momentum.values.reserve(3 * mesh.points.size());
  energy.values.reserve(mesh.points.size());
  for (size_t g = 0; g < sol.dims.size(); ++g) {
    const size_t n = pointCount(sol.dims[g]);
    std::ostringstream header;
    const char* names[] = {"fsmach", "alpha", "re", "time"};
    header << "PLOT3D solution grid " << g + 1 << ":";
    for (size_t k = 0; k < 4; ++k) header << " " << names[k] << " = " << qdec.real(sol.headerOffset[g] + k * size_t(rs), rs);
    diag.notes.push_back(header.str());
    auto value = [&](size_t var, size_t i) { return qdec.real(sol.dataOffset[g] + (var * n + i) * size_t(rs), rs); };
    for (size_t i = 0; i < n; ++i) {
      density.values.push_back(value(0, i));
      for (size_t c = 0; c < 3; ++c) momentum.values.push_back(value(1 + c, i));
      energy.values.push_back(value(4, i));
    }
  }
  mesh.fields.push_back(std::move(density));
  mesh.fields.push_back(std::move(momentum));
  mesh.fields.push_back(std::move(energy));
  addDerivedFields(mesh, gamma);
  return mesh;
}

}  // namespace vkvr
