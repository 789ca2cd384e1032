#include "mesh/tetrahedralize.h"

#include <algorithm>
#include <stdexcept>

namespace vkvr {
namespace {

// Faces in VTK vertex order, each wound with its normal pointing out of a
// validly ordered VTK cell (vtkHexahedron::Faces etc.; checked against
// vtkCellValidator). -1 ends a triangle.
struct FaceList {
  int count;
  int v[6][4];
};
constexpr FaceList kHexFaces{6, {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};
constexpr FaceList kWedgeFaces{5, {{0, 1, 2, -1}, {3, 5, 4, -1}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}};
constexpr FaceList kPyramidFaces{5, {{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}}};
constexpr FaceList kTetraFaces{4, {{0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}, {0, 2, 1, -1}}};

const FaceList& facesOf(CellType type) {
  switch (type) {
    case CellType::Tetra: return kTetraFaces;
    case CellType::Voxel:  // reordered to hexahedron order before use
    case CellType::Hexahedron: return kHexFaces;
    case CellType::Wedge: return kWedgeFaces;
    case CellType::Pyramid: return kPyramidFaces;
  }
  throw std::invalid_argument("unknown cell type");
}

}  // namespace

MeshField cellFieldPerTet(const MeshField& perCell, std::span<const int64_t> tetSourceCell) {
  MeshField out{perCell.name, FieldLocation::Cell, perCell.components, {}};
  const size_t k = size_t(perCell.components);
  out.values.resize(tetSourceCell.size() * k);
  for (size_t t = 0; t < tetSourceCell.size(); ++t)
    std::copy_n(perCell.values.begin() + std::ptrdiff_t(size_t(tetSourceCell[t]) * k), k,
                out.values.begin() + std::ptrdiff_t(t * k));
  return out;
}

int cellVertexCount(CellType type) {
  switch (type) {
    case CellType::Tetra: return 4;
    case CellType::Voxel:
    case CellType::Hexahedron: return 8;
    case CellType::Wedge: return 6;
    case CellType::Pyramid: return 5;
  }
  throw std::invalid_argument("unknown cell type");
}

const char* cellTypeName(CellType type) {
  switch (type) {
    case CellType::Tetra: return "tetra";
    case CellType::Voxel: return "voxel";
    case CellType::Hexahedron: return "hexahedron";
    case CellType::Wedge: return "wedge";
    case CellType::Pyramid: return "pyramid";
  }
  throw std::invalid_argument("unknown cell type");
}

int appendCellAsTets(CellType type, std::span<const int32_t> ids, const std::vector<glm::dvec3>& points,
                     std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag) {
  const int n = cellVertexCount(type);
  if (int(ids.size()) != n) throw std::invalid_argument("appendCellAsTets: wrong vertex count");
  int32_t v[8];
  std::copy(ids.begin(), ids.end(), v);
  if (type == CellType::Voxel) {  // voxel order is a hexahedron's with 2<->3 and 6<->7 swapped
    std::swap(v[2], v[3]);
    std::swap(v[6], v[7]);
  }

  glm::dvec3 lo = points[size_t(v[0])], hi = lo;
  for (int i = 1; i < n; ++i) {
    lo = glm::min(lo, points[size_t(v[i])]);
    hi = glm::max(hi, points[size_t(v[i])]);
  }
  const glm::dvec3 ext = hi - lo;
  const double h = std::max({ext.x, ext.y, ext.z});
  const double tol = kDegenerateRelativeVolume * h * h * h;

  int apex = 0;
  for (int i = 1; i < n; ++i)
    if (v[i] < v[apex]) apex = i;

  int appended = 0, dropped = 0;
  bool inverted = false;
  auto emit = [&](int32_t a, int32_t b, int32_t c, int32_t d) {
    // (a, c, b) faces the apex d, so a valid cell gives a positive tet.
    std::array<int32_t, 4> t{a, c, b, d};
    const double vol6 = 6.0 * signedVolume(points[size_t(t[0])], points[size_t(t[1])], points[size_t(t[2])],
                                           points[size_t(t[3])]);
    if (std::abs(vol6) <= tol || !std::isfinite(vol6)) {
      ++dropped;
      return;
    }
    if (vol6 < 0) {
      std::swap(t[1], t[2]);
      inverted = true;
    }
    tets.push_back(t);
    ++appended;
  };

  const FaceList& faces = facesOf(type);
  for (int f = 0; f < faces.count; ++f) {
    const int* fv = faces.v[f];
    const int m = fv[3] < 0 ? 3 : 4;
    if (std::find(fv, fv + m, apex) != fv + m) continue;
    if (m == 3) {
      emit(v[fv[0]], v[fv[1]], v[fv[2]], v[apex]);
      continue;
    }
    // Quad: cut along the diagonal through its smallest global id.
    int lowest = 0;
    for (int i = 1; i < 4; ++i)
      if (v[fv[i]] < v[fv[lowest]]) lowest = i;
    const int a = fv[lowest], b = fv[(lowest + 1) % 4], c = fv[(lowest + 2) % 4], d = fv[(lowest + 3) % 4];
    emit(v[a], v[b], v[c], v[apex]);
    emit(v[a], v[c], v[d], v[apex]);
  }

  if (inverted) ++diag.inverted_cells;
  if (dropped > 0) {
    diag.degenerate_tets += dropped;
    ++diag.degenerate_cells;
    if (appended == 0) ++diag.dropped_cells;
  }
  return appended;
}

void appendStructuredGridAsTets(std::array<int, 3> dims, const std::vector<glm::dvec3>& points,
                                std::span<const int32_t> blank,
                                std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag,
                                std::vector<int64_t>& tetSourceCell) {
  const int64_t ni = dims[0], nj = dims[1], nk = dims[2];
  if (ni * nj * nk != int64_t(points.size()) || (!blank.empty() && blank.size() != points.size()))
    throw std::invalid_argument("appendStructuredGridAsTets: size mismatch");
  auto id = [&](int64_t i, int64_t j, int64_t k) { return int32_t(i + ni * (j + nj * k)); };
  int64_t cell = 0;
  for (int64_t k = 0; k + 1 < nk; ++k)
    for (int64_t j = 0; j + 1 < nj; ++j)
      for (int64_t i = 0; i + 1 < ni; ++i, ++cell) {
        const int32_t hex[8] = {id(i, j, k),     id(i + 1, j, k),     id(i + 1, j + 1, k),     id(i, j + 1, k),
                                id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
        if (!blank.empty() &&
            std::any_of(std::begin(hex), std::end(hex), [&](int32_t p) { return blank[size_t(p)] == 0; })) {
          ++diag.dropped_cells;
          continue;
        }
        const int added = appendCellAsTets(CellType::Hexahedron, hex, points, tets, diag);
        tetSourceCell.insert(tetSourceCell.end(), size_t(added), cell);
      }
}

void appendStructuredGridAsTets(std::array<int, 3> dims, const std::vector<glm::dvec3>& points,
                                std::span<const int32_t> blank,
                                std::vector<std::array<int32_t, 4>>& tets, MeshDiagnostics& diag) {
  std::vector<int64_t> unused;
  appendStructuredGridAsTets(dims, points, blank, tets, diag, unused);
}

}  // namespace vkvr
