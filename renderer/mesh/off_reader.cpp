// Tetrahedral OFF, as in the classic benchmark data of the HAVS-era papers:
//   nverts ntets
//   x y z scalar        (nverts lines; the scalar may be absent on every line)
//   i j k l             (ntets lines, 0-based; a leading "4" is accepted)
// Lines starting with '#' before the counts are comments.
#include <charconv>
#include <cmath>
#include <limits>

#include "mesh/readers.h"
#include "mesh/scanner.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

int64_t parseIndex(const Scanner& s, std::string_view t, size_t at) {
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    s.failAtLine(at, "expected a vertex index (an integer), found " + printable(t));
  return v;
}

}  // namespace

TetMesh readOff(const std::filesystem::path& file) {
  Scanner s(file);
  s.skipCommentLines('#');
  if (equalsIgnoreCase(s.peekToken(), "OFF")) s.token("OFF");
  s.atEnd();
  const size_t countsAt = s.pos();
  const int64_t nv = s.integer("vertex count"), nt = s.integer("tet count");
  if (nv <= 0 || nv > std::numeric_limits<int32_t>::max()) s.failAtLine(countsAt, "vertex count must be positive");
  if (nt <= 0) s.failAtLine(countsAt, "tet count must be positive");
  // Every vertex and tet line needs at least 8 characters.
  if (double(nv + nt) * 8 > double(s.size())) s.fail(s.pos(), "file too short for " + std::to_string(nv) +
                                                                  " vertices and " + std::to_string(nt) + " tets");
  s.skipLine();

  TetMesh mesh;
  mesh.points.resize(size_t(nv));
  MeshField scalar{"scalar", FieldLocation::Vertex, 1, {}};
  size_t perLine = 0;
  for (int64_t i = 0; i < nv; ++i) {
    s.atEnd();
    const size_t at = s.pos();
    if (s.remaining() == 0) s.failAtLine(at, "unexpected end of file after " + std::to_string(i) + " of " +
                                                 std::to_string(nv) + " vertices");
    const auto tok = s.lineTokens();
    if (perLine == 0) perLine = tok.size();
    if (tok.size() != perLine || (perLine != 3 && perLine != 4))
      s.failAtLine(at, "vertex " + std::to_string(i) + ": expected 'x y z scalar' (" + std::to_string(perLine) +
                           " values like the first vertex), found " + std::to_string(tok.size()) + " values");
    for (int a = 0; a < 3; ++a) {
      const double x = s.numberIn(tok[size_t(a)], at, "a coordinate");
      if (!std::isfinite(x)) s.failAtLine(at, "vertex " + std::to_string(i) + ": non-finite coordinate");
      mesh.points[size_t(i)][a] = x;
    }
    if (perLine == 4) scalar.values.push_back(s.numberIn(tok[3], at, "a scalar"));
  }
  mesh.diagnostics.source_cells["tetra"] = nt;
  for (int64_t t = 0; t < nt; ++t) {
    s.atEnd();
    const size_t at = s.pos();
    if (s.remaining() == 0)
      s.failAtLine(at, "unexpected end of file after " + std::to_string(t) + " of " + std::to_string(nt) + " tets");
    auto tok = s.lineTokens();
    if (tok.size() == 5 && tok[0] == "4") tok.erase(tok.begin());
    if (tok.size() != 4)
      s.failAtLine(at, "tet " + std::to_string(t) + ": expected 4 vertex indices, found " + std::to_string(tok.size()));
    int32_t ids[4];
    for (int k = 0; k < 4; ++k) {
      const int64_t v = parseIndex(s, tok[size_t(k)], at);
      if (v < 0 || v >= nv)
        s.failAtLine(at, "tet " + std::to_string(t) + ": vertex index " + std::to_string(v) + " out of range [0, " +
                             std::to_string(nv) + ")");
      ids[k] = int32_t(v);
    }
    appendCellAsTets(CellType::Tetra, ids, mesh.points, mesh.tets, mesh.diagnostics);
  }
  if (!s.atEnd()) s.failAtLine(s.pos(), "unexpected data after the last tet (wrong counts?)");
  if (!scalar.values.empty()) mesh.fields.push_back(std::move(scalar));
  return mesh;
}

}  // namespace vkvr
