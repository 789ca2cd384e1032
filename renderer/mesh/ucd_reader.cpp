// AVS UCD, ASCII (the layout of spx.inp):
//   # comments
//   nnodes ncells nnode_data ncell_data nmodel_data
//   id x y z                          (nnodes lines; ids are labels, any order)
//   id mat type n1 n2 ...             (ncells lines; type pt line tri quad tet pyr prism hex)
//   then node data, then cell data, each as:
//   ncomp size1 size2 ...             (sizes sum to the data count)
//   label, unit                       (one line per component group)
//   id v1 v2 ...                      (one line per node / cell)
// UCD vertex order differs from VTK's; cells are permuted to VTK order (as
// meshio and VTK's vtkAVSucdReader do) before splitting.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "mesh/readers.h"
#include "mesh/scanner.h"
#include "mesh/tetrahedralize.h"
#include "util/error.h"

namespace vkvr {
namespace {

struct UcdType {
  const char* name;
  const char* vtkName;  // for diagnostics.source_cells, the same names as the VTK readers'
  int nodes;
  int vtkType;           // 0: not a volume cell (skipped)
  std::array<int, 8> toVtk;  // vtk vertex i = ucd vertex toVtk[i]
};

constexpr UcdType kUcdTypes[] = {
    {"pt", "vertex", 1, 0, {}},
    {"line", "line", 2, 0, {}},
    {"tri", "triangle", 3, 0, {}},
    {"quad", "quad", 4, 0, {}},
    {"tet", "tetra", 4, 10, {0, 1, 3, 2}},
    {"pyr", "pyramid", 5, 14, {1, 2, 3, 4, 0}},
    {"prism", "wedge", 6, 13, {3, 4, 5, 0, 1, 2}},
    {"hex", "hexahedron", 8, 12, {4, 5, 6, 7, 0, 1, 2, 3}},
};

class UcdParser {
 public:
  explicit UcdParser(const std::filesystem::path& file) : s_(file) {}
  TetMesh parse();

 private:
  int64_t integerOn(std::string_view t, size_t at, const char* what) const {
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (ec != std::errc() || end != t.data() + t.size())
      s_.failAtLine(at, std::string("expected ") + what + " (an integer), found " + printable(t));
    return v;
  }
  std::vector<std::string_view> line(const char* what, size_t& at) {
    s_.atEnd();
    at = s_.pos();
    if (s_.remaining() == 0) s_.failAtLine(at, std::string("unexpected end of file; expected ") + what);
    return s_.lineTokens();
  }
  // Reads one data block (node or cell data) for count entities whose ids map
  // through index; returns fields with values per entity.
  std::vector<MeshField> readData(int64_t count, const std::unordered_map<int64_t, int64_t>& index,
                                  FieldLocation location, const char* kind);

  Scanner s_;
};

std::vector<MeshField> UcdParser::readData(int64_t count, const std::unordered_map<int64_t, int64_t>& index,
                                           FieldLocation location, const char* kind) {
  size_t at = 0;
  auto head = line("the component count line of the data", at);
  const int64_t ncomp = integerOn(head.empty() ? "" : head[0], at, "component count");
  if (ncomp < 1 || ncomp > 1000 || head.size() != size_t(ncomp) + 1)
    s_.failAtLine(at, std::string(kind) + " data: expected 'ncomp size1 ... size_ncomp'");
  std::vector<MeshField> fields;
  int total = 0;
  for (int64_t c = 0; c < ncomp; ++c) {
    const int64_t size = integerOn(head[size_t(c) + 1], at, "component size");
    if (size < 1 || size > 1000) s_.failAtLine(at, "component size must be 1 to 1000");
    MeshField f;
    f.location = location;
    f.components = int(size);
    f.values.assign(size_t(count) * size_t(size), std::numeric_limits<double>::quiet_NaN());
    fields.push_back(std::move(f));
    total += int(size);
  }
  for (MeshField& f : fields) {
    s_.atEnd();
    at = s_.pos();
    if (s_.remaining() == 0) s_.failAtLine(at, "unexpected end of file; expected a 'label, unit' line");
    std::string_view label = s_.restOfLine();
    label = label.substr(0, label.find(','));
    while (!label.empty() && (label.back() == ' ' || label.back() == '\t')) label.remove_suffix(1);
    while (!label.empty() && (label.front() == ' ' || label.front() == '\t')) label.remove_prefix(1);
    if (label.empty()) s_.failAtLine(at, "empty data label");
    f.name = std::string(label);
  }
  std::vector<bool> seen(size_t(count), false);
  for (int64_t i = 0; i < count; ++i) {
    auto tok = line("a data line 'id values...'", at);
    if (tok.size() != size_t(total) + 1)
      s_.failAtLine(at, std::string(kind) + " data line: expected an id and " + std::to_string(total) +
                            " values, found " + std::to_string(tok.size()) + " tokens");
    const int64_t id = integerOn(tok[0], at, "an id");
    const auto it = index.find(id);
    if (it == index.end()) s_.failAtLine(at, std::string(kind) + " data for unknown id " + std::to_string(id));
    if (seen[size_t(it->second)]) s_.failAtLine(at, std::string(kind) + " data for id " + std::to_string(id) + " given twice");
    seen[size_t(it->second)] = true;
    size_t k = 1;
    for (MeshField& f : fields)
      for (int c = 0; c < f.components; ++c)
        f.values[size_t(it->second) * size_t(f.components) + size_t(c)] = s_.numberIn(tok[k++], at, "a data value");
  }
  return fields;
}

TetMesh UcdParser::parse() {
  s_.skipCommentLines('#');
  size_t at = 0;
  auto head = line("'nnodes ncells nnode_data ncell_data nmodel_data'", at);
  if (head.size() != 5) s_.failAtLine(at, "expected 'nnodes ncells nnode_data ncell_data nmodel_data'");
  const int64_t nn = integerOn(head[0], at, "node count"), nc = integerOn(head[1], at, "cell count");
  const int64_t nnd = integerOn(head[2], at, "node data count"), ncd = integerOn(head[3], at, "cell data count");
  if (nn <= 0 || nn > std::numeric_limits<int32_t>::max() || nc <= 0 || nnd < 0 || ncd < 0)
    s_.failAtLine(at, "counts out of range");
  // Each node or cell line needs at least 8 characters.
  if (double(nn + nc) * 8 > double(s_.size()))
    s_.failAtLine(at, "file too short for " + std::to_string(nn) + " nodes and " + std::to_string(nc) + " cells");

  TetMesh mesh;
  mesh.points.resize(size_t(nn));
  std::unordered_map<int64_t, int64_t> nodeIndex, cellIndex;
  nodeIndex.reserve(size_t(nn));
  for (int64_t i = 0; i < nn; ++i) {
    auto tok = line("a node line 'id x y z'", at);
    if (tok.size() != 4) s_.failAtLine(at, "node " + std::to_string(i + 1) + ": expected 'id x y z'");
    const int64_t id = integerOn(tok[0], at, "a node id");
    if (!nodeIndex.emplace(id, i).second) s_.failAtLine(at, "node id " + std::to_string(id) + " given twice");
    for (int a = 0; a < 3; ++a) {
      const double x = s_.numberIn(tok[size_t(a) + 1], at, "a coordinate");
      if (!std::isfinite(x)) s_.failAtLine(at, "node id " + std::to_string(id) + ": non-finite coordinate");
      mesh.points[size_t(i)][a] = x;
    }
  }

  std::vector<int64_t> tetSource;
  MeshDiagnostics& diag = mesh.diagnostics;
  for (int64_t c = 0; c < nc; ++c) {
    auto tok = line("a cell line 'id mat type n1 ...'", at);
    if (tok.size() < 3) s_.failAtLine(at, "cell " + std::to_string(c + 1) + ": expected 'id mat type n1 ...'");
    const int64_t id = integerOn(tok[0], at, "a cell id");
    if (!cellIndex.emplace(id, c).second) s_.failAtLine(at, "cell id " + std::to_string(id) + " given twice");
    const auto type = std::find_if(std::begin(kUcdTypes), std::end(kUcdTypes),
                                   [&](const UcdType& u) { return equalsIgnoreCase(tok[2], u.name); });
    if (type == std::end(kUcdTypes))
      s_.failAtLine(at, "cell id " + std::to_string(id) + ": unknown cell type " + printable(tok[2]) +
                            " (expected pt, line, tri, quad, tet, pyr, prism or hex)");
    if (tok.size() != size_t(type->nodes) + 3)
      s_.failAtLine(at, "cell id " + std::to_string(id) + ": a " + type->name + " needs " +
                            std::to_string(type->nodes) + " nodes, found " + std::to_string(tok.size() - 3));
    int32_t ucd[8];
    for (int k = 0; k < type->nodes; ++k) {
      const int64_t nid = integerOn(tok[size_t(k) + 3], at, "a node id");
      const auto it = nodeIndex.find(nid);
      if (it == nodeIndex.end())
        s_.failAtLine(at, "cell id " + std::to_string(id) + ": unknown node id " + std::to_string(nid));
      ucd[k] = int32_t(it->second);
    }
    ++diag.source_cells[type->vtkName];
    if (type->vtkType == 0) {
      ++diag.skipped_cells;
      continue;
    }
    const CellType ct = static_cast<CellType>(type->vtkType);
    int32_t vtk[8];
    for (int k = 0; k < type->nodes; ++k) vtk[k] = ucd[type->toVtk[size_t(k)]];
    const int added = appendCellAsTets(ct, std::span<const int32_t>(vtk, size_t(type->nodes)), mesh.points,
                                       mesh.tets, diag);
    tetSource.insert(tetSource.end(), size_t(added), c);
  }
  if (nc == diag.skipped_cells) s_.failAtLine(at, "no volume cells (tet, pyr, prism or hex) in the file");
  if (diag.skipped_cells > 0) diag.notes.push_back("skipped " + std::to_string(diag.skipped_cells) + " non-volume cells");

  if (nnd > 0)
    for (MeshField& f : readData(nn, nodeIndex, FieldLocation::Vertex, "node")) mesh.fields.push_back(std::move(f));
  if (ncd > 0)
    for (const MeshField& f : readData(nc, cellIndex, FieldLocation::Cell, "cell"))
      mesh.fields.push_back(cellFieldPerTet(f, tetSource));
  return mesh;
}

}  // namespace

TetMesh readUcd(const std::filesystem::path& file) { return UcdParser(file).parse(); }

}  // namespace vkvr
