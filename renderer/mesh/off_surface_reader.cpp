// Geomview OFF surfaces (triangle_mesh.h): the header keyword ("OFF", or
// "NOFF" with vertex normals; optional), "nv nf ne", then nv vertex lines
// "x y z [nx ny nz]" and nf face lines "n i_1 ... i_n" (0-based). Colours
// (COFF, or values after a face's indices) are refused: the object's colour
// is the spec's. '#' starts a comment line before the counts.
#include "mesh/scanner.h"
#include "mesh/surface_builder.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {

TriangleMesh readOffSurface(const std::filesystem::path& file) {
  Scanner s(file);
  SurfaceBuilder b(s);
  s.skipCommentLines('#');
  s.atEnd();
  bool normals = false;
  if (const std::string_view head = s.peekToken(); equalsIgnoreCase(head, "OFF") || equalsIgnoreCase(head, "NOFF")) {
    normals = equalsIgnoreCase(head, "NOFF");
    s.token("OFF");
  } else if (!head.empty() && !(head[0] >= '0' && head[0] <= '9')) {
    s.fail(s.pos(), "expected the header OFF or NOFF (or the vertex count), found " + printable(head) +
                        " (colours, texture coordinates and 4-D variants are not read)");
  }
  s.skipCommentLines('#');
  s.atEnd();
  const size_t countsAt = s.pos();
  const int64_t nv = s.integer("the vertex count"), nf = s.integer("the face count");
  s.integer("the edge count");
  if (nv <= 0 || nv > int64_t(1) << 31) s.failAtLine(countsAt, "the vertex count must be positive");
  if (nf <= 0) s.failAtLine(countsAt, "the face count must be positive");
  // A vertex needs at least 6 characters, a face 8.
  if (double(nv) * 6 + double(nf) * 8 > double(s.size()))
    s.fail(countsAt, "file too short for " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces");
  s.skipLine();
  const size_t perVertex = normals ? 6 : 3;
  for (int64_t i = 0; i < nv; ++i) {
    s.skipCommentLines('#');
    if (s.atEnd()) s.fail(s.pos(), "unexpected end of file after " + std::to_string(i) + " of " + std::to_string(nv) +
                                       " vertices");
    const size_t at = s.pos();
    const auto tok = s.lineTokens();
    if (tok.size() != perVertex)
      s.failAtLine(at, "vertex " + std::to_string(i) + ": expected " + (normals ? "'x y z nx ny nz'" : "'x y z'") +
                           ", found " + std::to_string(tok.size()) + " values");
    b.addPoint({s.numberIn(tok[0], at, "x"), s.numberIn(tok[1], at, "y"), s.numberIn(tok[2], at, "z")}, at);
    if (normals)
      b.addNormal({s.numberIn(tok[3], at, "nx"), s.numberIn(tok[4], at, "ny"), s.numberIn(tok[5], at, "nz")});
  }
  std::vector<int64_t> ids;
  for (int64_t f = 0; f < nf; ++f) {
    s.skipCommentLines('#');
    if (s.atEnd())
      s.fail(s.pos(), "unexpected end of file after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const size_t at = s.pos();
    const auto tok = s.lineTokens();  // not empty: atEnd() stopped at a token
    const int64_t n = s.integerIn(tok[0], at, "the face's vertex count");
    if (n < 0 || size_t(n) + 1 != tok.size())
      s.failAtLine(at, "face " + std::to_string(f) + ": " + std::to_string(tok.size() - 1) +
                           " values after a vertex count of " + std::to_string(n) +
                           " (face colours are not read; the object's colour is the spec's)");
    ids.resize(size_t(n));
    for (int64_t k = 0; k < n; ++k) ids[size_t(k)] = s.integerIn(tok[size_t(k) + 1], at, "a vertex index");
    b.addPolygon(ids.data(), normals ? ids.data() : nullptr, ids.size(), at);
  }
  if (!s.atEnd()) s.failAtLine(s.pos(), "unexpected data after the last face (wrong counts?)");
  return b.finish();
}

}  // namespace vkvr
