#include "vtu_writer.h"

#include <fstream>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

#include "util/atomic_file.h"
#include "util/error.h"

namespace vkvr::harness {
namespace {

constexpr int kVtkTetra = 10;

template <class Range, class Fn>
void dataArray(std::ostream& out, const char* type, const char* name, int components, const Range& range, Fn value) {
  out << "<DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
      << "\" format=\"ascii\">\n";
  size_t n = 0;
  for (const auto& item : range) {
    value(out, item);
    out << (++n % 8 == 0 ? '\n' : ' ');
  }
  out << "\n</DataArray>\n";
}

}  // namespace

void writeCellsVtu(const std::filesystem::path& file, const std::vector<Volume>& volumes,
                   const std::vector<BlobCells>& blobs) {
  struct Cell {
    int32_t blob;
    double threshold;
    CellRef ref;
  };
  std::vector<Cell> cells;
  for (const BlobCells& b : blobs)
    for (const CellRef& c : b.cells) {
      if (c.volume < 0 || size_t(c.volume) >= volumes.size() || c.tet < 0 ||
          size_t(c.tet) >= volumes[size_t(c.volume)].mesh.tets.size())
        throw std::out_of_range("writeCellsVtu: blob " + std::to_string(b.blob) + " names a cell outside the grids");
      cells.push_back({int32_t(b.blob), b.threshold, c});
    }

  // Only the points the cells use, numbered in first-use order.
  std::vector<std::vector<int64_t>> pointIndex(volumes.size());
  for (size_t v = 0; v < volumes.size(); ++v) pointIndex[v].assign(volumes[v].mesh.points.size(), -1);
  std::vector<std::pair<int32_t, int32_t>> points;  // (volume, point)
  std::vector<int64_t> connectivity;
  for (const Cell& c : cells)
    for (int32_t p : volumes[size_t(c.ref.volume)].mesh.tets[size_t(c.ref.tet)]) {
      int64_t& index = pointIndex[size_t(c.ref.volume)][size_t(p)];
      if (index < 0) index = int64_t(points.size()), points.emplace_back(c.ref.volume, p);
      connectivity.push_back(index);
    }

  bool allVertex = !volumes.empty(), allCell = !volumes.empty();
  for (const Volume& v : volumes) {
    allVertex = allVertex && v.location == FieldLocation::Vertex;
    allCell = allCell && v.location == FieldLocation::Cell;
  }
  std::vector<int64_t> firstTet(volumes.size(), 0);
  for (size_t v = 1; v < volumes.size(); ++v) firstTet[v] = firstTet[v - 1] + int64_t(volumes[v - 1].mesh.tets.size());

  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(std::numeric_limits<double>::max_digits10);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
         "<UnstructuredGrid>\n<Piece NumberOfPoints=\""
      << points.size() << "\" NumberOfCells=\"" << cells.size() << "\">\n";
  out << "<PointData>\n";
  if (allVertex)
    dataArray(out, "Float64", "scalar", 1, points,
              [&](std::ostream& o, const auto& p) { o << volumes[size_t(p.first)].scalar[size_t(p.second)]; });
  out << "</PointData>\n<CellData>\n";
  dataArray(out, "Int32", "blob", 1, cells, [](std::ostream& o, const Cell& c) { o << c.blob; });
  dataArray(out, "Float64", "threshold", 1, cells, [](std::ostream& o, const Cell& c) { o << c.threshold; });
  dataArray(out, "Int64", "cell_id", 1, cells,
            [&](std::ostream& o, const Cell& c) { o << firstTet[size_t(c.ref.volume)] + c.ref.tet; });
  dataArray(out, "Int32", "volume", 1, cells, [](std::ostream& o, const Cell& c) { o << c.ref.volume; });
  dataArray(out, "Int32", "tet", 1, cells, [](std::ostream& o, const Cell& c) { o << c.ref.tet; });
  if (allCell)
    dataArray(out, "Float64", "scalar", 1, cells, [&](std::ostream& o, const Cell& c) {
      o << volumes[size_t(c.ref.volume)].scalar[size_t(c.ref.tet)];
    });
  out << "</CellData>\n<Points>\n";
  dataArray(out, "Float64", "Points", 3, points, [&](std::ostream& o, const auto& p) {
    const glm::dvec3& x = volumes[size_t(p.first)].mesh.points[size_t(p.second)];
    o << x.x << ' ' << x.y << ' ' << x.z;
  });
  out << "</Points>\n<Cells>\n";
  dataArray(out, "Int64", "connectivity", 1, connectivity, [](std::ostream& o, int64_t i) { o << i; });
  std::vector<int64_t> offsets(cells.size());
  for (size_t c = 0; c < cells.size(); ++c) offsets[c] = int64_t(4 * (c + 1));
  dataArray(out, "Int64", "offsets", 1, offsets, [](std::ostream& o, int64_t i) { o << i; });
  dataArray(out, "UInt8", "types", 1, cells, [](std::ostream& o, const Cell&) { o << kVtkTetra; });
  out << "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";

  checkWritable(file);
  const std::string text = out.str();
  writeAtomically(file, [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f.write(text.data(), std::streamsize(text.size()));
    f.close();
    if (!f) throw InputError(file.string(), "", "a writable file (writing failed)");
  });
}

}  // namespace vkvr::harness
