// STL (triangle_mesh.h). Binary when the file's size is exactly what its
// facet count says (84 + 50 n bytes: binary files may begin with "solid"
// too), else ascii. Facet normals are the writer's, often zero: the
// geometric normals are used, and none count as vertex normals.
#include <cstring>

#include "mesh/sample_type.h"
#include "mesh/scanner.h"
#include "mesh/surface_builder.h"
#include "mesh/triangle_mesh.h"

namespace vkvr {
namespace {

void expectWord(Scanner& s, const char* word) {
  const size_t at = s.pos();
  const std::string_view t = s.token(word);
  if (!equalsIgnoreCase(t, word)) s.failAtLine(at, std::string("expected '") + word + "', found " + printable(t));
}

}  // namespace

TriangleMesh readStl(const std::filesystem::path& file) {
  Scanner s(file);
  SurfaceBuilder b(s);
  const int64_t noNormals[3] = {-1, -1, -1};
  uint64_t facets = 0;
  if (s.size() >= 84) {
    const uint32_t n = loadValue<uint32_t>(reinterpret_cast<const uint8_t*>(s.bytes(84, "the header")) + 80, false);
    facets = n;
    if (s.size() == 84 + 50 * uint64_t(n)) {
      s.useByteOffsets();
      for (uint32_t f = 0; f < n; ++f) {
        const size_t at = s.pos();
        const uint8_t* p = reinterpret_cast<const uint8_t*>(s.bytes(50, "a facet"));
        int64_t ids[3];
        for (int k = 0; k < 3; ++k) {
          double v[3];
          loadSamples(SampleType::Float32, p + 12 + 12 * k, 3, false, v);
          ids[k] = int64_t(b.pointCount());
          b.addPoint({v[0], v[1], v[2]}, at);
        }
        b.addPolygon(ids, noNormals, 3, at);
      }
      return b.finish();
    }
  }
  Scanner t(file);
  SurfaceBuilder a(t);
  if (!equalsIgnoreCase(t.peekToken(), "solid"))
    t.fail(0, "neither binary STL (84 + 50 n bytes for the header's n = " + std::to_string(facets) + " facets: " +
                  std::to_string(84 + 50 * facets) + ", the file has " + std::to_string(t.size()) +
                  ") nor ascii STL (which begins with 'solid')");
  expectWord(t, "solid");
  t.skipLine();  // the solid's name
  for (;;) {
    if (t.atEnd()) t.fail(t.pos(), "unexpected end of file; expected 'facet' or 'endsolid'");
    const size_t at = t.pos();
    const std::string_view w = t.token("facet or endsolid");
    if (equalsIgnoreCase(w, "endsolid")) {
      t.skipLine();
      if (!t.atEnd()) t.failAtLine(t.pos(), "unexpected data after endsolid");
      break;
    }
    if (!equalsIgnoreCase(w, "facet")) t.failAtLine(at, "expected 'facet' or 'endsolid', found " + printable(w));
    expectWord(t, "normal");
    for (int k = 0; k < 3; ++k) t.number("a facet normal component");
    expectWord(t, "outer");
    expectWord(t, "loop");
    int64_t ids[3];
    for (int k = 0; k < 3; ++k) {
      expectWord(t, "vertex");
      const size_t vat = t.pos();
      const double x = t.number("x"), y = t.number("y"), z = t.number("z");
      ids[k] = int64_t(a.pointCount());
      a.addPoint({x, y, z}, vat);
    }
    expectWord(t, "endloop");
    expectWord(t, "endfacet");
    a.addPolygon(ids, noNormals, 3, at);
  }
  return a.finish();
}

}  // namespace vkvr
