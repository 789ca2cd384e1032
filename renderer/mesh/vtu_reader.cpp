// VTK XML UnstructuredGrid (.vtu) reader: points, cells and their data;
// the DataArray encodings are mesh/vtk_xml.h's.
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "mesh/readers.h"
#include "mesh/tetrahedralize.h"
#include "mesh/vtk_xml.h"
#include "util/error.h"

namespace vkvr {
namespace {

// VTK's linear cell types below 3-D: read, counted and skipped.
struct FlatCell {
  int vtkType;
  const char* name;
  int vertices;  // -1: any number
};
constexpr FlatCell kFlatCells[] = {
    {1, "vertex", 1},    {2, "poly_vertex", -1}, {3, "line", 2},    {4, "poly_line", -1}, {5, "triangle", 3},
    {6, "triangle_strip", -1}, {7, "polygon", -1}, {8, "pixel", 4}, {9, "quad", 4},
};

}  // namespace

TetMesh readVtu(const std::filesystem::path& file) {
  const VtkXmlFile vtu(file, "UnstructuredGrid");
  const std::string& path = vtu.path();
  const XmlElement* grid = &vtu.dataset();

  TetMesh mesh;
  MeshDiagnostics& diag = mesh.diagnostics;
  int pieceIndex = -1;
  for (const XmlElement& piece : grid->children) {
    if (piece.name != "Piece") continue;
    ++pieceIndex;
    const int64_t npts = vtu.countAttribute(piece, "NumberOfPoints");
    const int64_t ncells = vtu.countAttribute(piece, "NumberOfCells");
    const auto base = int32_t(mesh.points.size());
    if (int64_t(base) + npts > int64_t(INT32_MAX)) vtu.fail(piece, "too many points");

    const XmlElement* pointsEl = child(piece, "Points");
    const XmlElement* pointsArray = pointsEl ? child(*pointsEl, "DataArray") : nullptr;
    if (pointsArray == nullptr && npts > 0) vtu.fail(piece, "<Piece> has no <Points><DataArray>");
    if (pointsArray) {
      if (vtu.components(*pointsArray) != 3)
        vtu.fail(*pointsArray, "Points must have NumberOfComponents=\"3\"");
      const std::vector<double> xyz = vtu.values(*pointsArray, 3 * npts);
      for (int64_t i = 0; i < npts; ++i) {
        const glm::dvec3 p{xyz[size_t(3 * i)], xyz[size_t(3 * i + 1)], xyz[size_t(3 * i + 2)]};
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
          vtu.fail(*pointsArray, "non-finite coordinate at point " + std::to_string(i));
        mesh.points.push_back(p);
      }
    }

    // Cells.
    const XmlElement* cellsEl = child(piece, "Cells");
    if (cellsEl == nullptr && ncells > 0) vtu.fail(piece, "<Piece> has no <Cells>");
    std::vector<double> connectivity, offsets, types;
    if (cellsEl) {
      const XmlElement *conn = nullptr, *offs = nullptr, *typs = nullptr;
      for (const XmlElement& da : cellsEl->children) {
        const std::string name = da.attributeOr("Name", "");
        if (name == "connectivity") conn = &da;
        else if (name == "offsets") offs = &da;
        else if (name == "types") typs = &da;
        else if (name == "faces" || name == "faceoffsets")
          vtu.fail(da, "polyhedral cells are not supported");
      }
      if (!conn || !offs || !typs)
        vtu.fail(*cellsEl, "<Cells> needs DataArrays named connectivity, offsets and types");
      offsets = vtu.values(*offs, ncells);
      types = vtu.values(*typs, ncells);
      double previous = 0;
      for (int64_t c = 0; c < ncells; ++c) {
        if (!(offsets[size_t(c)] >= previous) || offsets[size_t(c)] > double(INT32_MAX))
          vtu.fail(*offs, "offsets must be non-decreasing (cell " + std::to_string(c) + ")");
        previous = offsets[size_t(c)];
      }
      connectivity = vtu.values(*conn, ncells > 0 ? int64_t(offsets.back()) : -1);
    }

    std::vector<int32_t> tetsPerCell(size_t(ncells), 0);
    std::vector<int32_t> ids;
    for (int64_t c = 0; c < ncells; ++c) {
      const auto begin = size_t(c == 0 ? 0.0 : offsets[size_t(c - 1)]);
      const auto end = size_t(offsets[size_t(c)]);
      const double t = types[size_t(c)];
      const bool volumetric = t >= 10 && t <= 14;
      const FlatCell* flat = nullptr;
      for (const FlatCell& f : kFlatCells)
        if (double(f.vtkType) == t) flat = &f;
      if (!volumetric && flat == nullptr)
        throw InputError(path, "cell " + std::to_string(c), "unsupported VTK cell type " + std::to_string(t) +
                                                                " (linear cells only: types 1-14)");
      const CellType type = volumetric ? CellType(int(t)) : CellType::Tetra;
      const int vertices = volumetric ? cellVertexCount(type) : flat->vertices;
      const char* name = volumetric ? cellTypeName(type) : flat->name;
      if (vertices >= 0 && end - begin != size_t(vertices))
        throw InputError(path, "cell " + std::to_string(c), std::string(name) + " needs " + std::to_string(vertices) +
                                                                " vertices, has " + std::to_string(end - begin));
      ++diag.source_cells[name];
      ids.clear();
      for (size_t k = begin; k < end; ++k) {
        const double id = connectivity[k];
        if (!(id >= 0 && id < double(npts)) || id != std::floor(id))
          throw InputError(path, "cell " + std::to_string(c),
                           "vertex index " + std::to_string(id) + " out of range [0, " + std::to_string(npts) + ")");
        ids.push_back(base + int32_t(id));
      }
      if (!volumetric) {
        ++diag.skipped_cells;
        continue;
      }
      tetsPerCell[size_t(c)] = appendCellAsTets(type, std::span<const int32_t>(ids), mesh.points, mesh.tets, diag);
    }

    // Fields: point data as read; cell data repeated on each tet of its cell.
    auto readFields = [&](const char* section, FieldLocation location, int64_t count) {
      const XmlElement* data = child(piece, section);
      if (data == nullptr) return;
      for (const XmlElement& da : data->children) {
        if (da.name != "DataArray") continue;
        const std::string name = da.attributeOr("Name", "");
        if (name.empty()) vtu.fail(da, "DataArray without a Name");
        const int comps = vtu.components(da);
        const std::vector<double> v = vtu.values(da, comps * count);
        MeshField* field = nullptr;
        for (MeshField& f : mesh.fields)
          if (f.name == name && f.location == location) field = &f;
        if (field == nullptr) {
          if (pieceIndex > 0)
            vtu.fail(da, "field not present in the earlier pieces");
          mesh.fields.push_back(MeshField{name, location, comps, {}, sampleTypeName(vtu.type(da))});
          field = &mesh.fields.back();
        } else if (field->components != comps) {
          vtu.fail(da, "NumberOfComponents differs from the earlier pieces");
        }
        if (location == FieldLocation::Vertex) {
          field->values.insert(field->values.end(), v.begin(), v.end());
        } else {
          for (int64_t c = 0; c < count; ++c)
            for (int32_t k = 0; k < tetsPerCell[size_t(c)]; ++k)
              field->values.insert(field->values.end(), v.begin() + c * comps, v.begin() + (c + 1) * comps);
        }
      }
    };
    readFields("PointData", FieldLocation::Vertex, npts);
    readFields("CellData", FieldLocation::Cell, ncells);
  }
  if (diag.skipped_cells > 0)
    diag.notes.push_back("VTU: " + std::to_string(diag.skipped_cells) + " cells of dimension < 3 ignored");
  for (const MeshField& f : mesh.fields) {
    const size_t n = f.location == FieldLocation::Vertex ? mesh.points.size() : mesh.tets.size();
    if (f.values.size() != n * size_t(f.components))
      throw InputError(path, "field '" + f.name + "'", "not present in every piece");
  }
  return mesh;
}

}  // namespace vkvr
