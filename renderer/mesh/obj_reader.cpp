// Wavefront OBJ (triangle_mesh.h): vertices "v x y z [w]", normals
// "vn x y z", faces "f c_1 c_2 c_3 ..." with corners v, v/vt, v/vt/vn or
// v//vn (1-based; negative: counted back from the last one so far).
// Everything else (vt, o, g, s, usemtl, mtllib, lines, points) is read past:
// it does not change the surface.
#include <vector>

#include "mesh/scanner.h"
#include "mesh/surface_builder.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {
namespace {

// A 1-based (or negative, relative) OBJ index into a list of n so far, as 0-based.
int64_t objIndex(const Scanner& s, std::string_view t, size_t at, size_t n, const char* what) {
  const int64_t i = s.integerIn(t, at, what);
  if (i == 0) s.failAtLine(at, std::string(what) + " 0: OBJ indices start at 1 (or count back from -1)");
  const int64_t k = i > 0 ? i - 1 : int64_t(n) + i;
  if (k < 0 || k >= int64_t(n))
    s.failAtLine(at, std::string(what) + " " + std::to_string(i) + " refers to none of the " + std::to_string(n) +
                         " defined so far");
  return k;
}

}  // namespace

TriangleMesh readObj(const std::filesystem::path& file) {
  Scanner s(file);
  SurfaceBuilder b(s);
  std::vector<int64_t> ids, normals;
  while (!s.atEnd()) {
    const size_t at = s.pos();
    const auto tok = s.lineTokens();
    if (tok.empty() || tok[0][0] == '#') continue;
    if (tok[0] == "v") {
      if (tok.size() != 4 && tok.size() != 5) s.failAtLine(at, "expected 'v x y z [w]'");
      b.addPoint({s.numberIn(tok[1], at, "x"), s.numberIn(tok[2], at, "y"), s.numberIn(tok[3], at, "z")}, at);
    } else if (tok[0] == "vn") {
      if (tok.size() != 4) s.failAtLine(at, "expected 'vn x y z'");
      b.addNormal({s.numberIn(tok[1], at, "x"), s.numberIn(tok[2], at, "y"), s.numberIn(tok[3], at, "z")});
    } else if (tok[0] == "f") {
      ids.clear();
      normals.clear();
      for (size_t k = 1; k < tok.size(); ++k) {
        const std::string_view c = tok[k];
        const size_t slash = c.find('/');
        ids.push_back(objIndex(s, c.substr(0, slash), at, b.pointCount(), "vertex index"));
        const size_t second = slash == std::string_view::npos ? slash : c.find('/', slash + 1);
        normals.push_back(second == std::string_view::npos
                              ? -1
                              : objIndex(s, c.substr(second + 1), at, b.normalCount(), "normal index"));
      }
      b.addPolygon(ids.data(), normals.data(), ids.size(), at);
    }
  }
  return b.finish();
}

}  // namespace vkvr
