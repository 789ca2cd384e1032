// --cells-out: the file is read back by VTK's own XML reader (the one
// ParaView uses), through Debian's python3-vtk9, and its cells, points and
// arrays compared with what was written.
#include "vtu_writer.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "util/error.h"

namespace vkvr::harness {
namespace {

namespace fs = std::filesystem;

// The system interpreter (python3-vtk9 is a Debian package, not a pip one).
constexpr const char* kPython = "/usr/bin/python3";

bool haveVtkPython() {
  std::string command = kPython;
  command.append(" -c 'import vtkmodules.vtkIOXML' >/dev/null 2>&1");
  return std::system(command.c_str()) == 0;
}

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

std::vector<Volume> twoVolumes() {
  std::vector<Volume> v(2);
  v[0].mesh.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  v[0].mesh.tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
  v[0].scalar = {0.0, 0.25, 0.5, 0.75, 1.0};
  v[1].mesh.points = {{5, 0, 0}, {6, 0, 0}, {5, 1, 0}, {5, 0, 1.5}};
  v[1].mesh.tets = {{0, 1, 2, 3}};
  v[1].scalar = {2.0, 3.0, 4.0, 5.0};
  return v;
}

TEST(VtuWriter, VtkReadsBackCellsPointsAndArrays) {
  if (!haveVtkPython()) GTEST_SKIP() << kPython << " cannot import VTK (python3-vtk9 missing)";
  const fs::path file = fs::temp_directory_path() / "vkvr_vtu_writer_test.vtu";
  const std::vector<Volume> volumes = twoVolumes();
  // Blob 1: tets 0 and 1 of grid 0; blob 2: tet 1 of grid 0 and tet 0 of grid 1.
  writeCellsVtu(file, volumes, {{1, 0.05, {{0, 0}, {0, 1}}}, {2, 0.1, {{0, 1}, {1, 0}}}});
  const std::string script =
      "import vtkmodules.vtkIOXML as x\n"
      "from vtkmodules.util.numpy_support import vtk_to_numpy as n\n"
      "r = x.vtkXMLUnstructuredGridReader(); r.SetFileName('" + file.string() + "'); r.Update()\n"
      "g = r.GetOutput()\n"
      "print(g.GetNumberOfCells(), g.GetNumberOfPoints())\n"
      "print(*[g.GetCellType(i) for i in range(g.GetNumberOfCells())])\n"
      "for a in ('blob', 'threshold', 'cell_id', 'volume', 'tet'): print(*n(g.GetCellData().GetArray(a)))\n"
      "for c in range(g.GetNumberOfCells()):\n"
      "  ids = g.GetCell(c).GetPointIds()\n"
      "  print(*['%g' % v for i in range(4) for v in g.GetPoint(ids.GetId(i))])\n"
      "  print(*['%g' % g.GetPointData().GetArray('scalar').GetValue(ids.GetId(i)) for i in range(4)])\n";
  const fs::path py = fs::temp_directory_path() / "vkvr_vtu_writer_test.py";
  std::ofstream(py) << script;
  std::istringstream out(run(std::string(kPython) + " " + py.string() + " 2>&1"));
  std::string line;
  std::getline(out, line);
  EXPECT_EQ(line, "4 9");  // 4 (blob, cell) pairs; grid 0 uses 5 points, grid 1 4
  std::getline(out, line);
  EXPECT_EQ(line, "10 10 10 10");  // VTK_TETRA
  std::getline(out, line);
  EXPECT_EQ(line, "1 1 2 2");
  std::getline(out, line);
  EXPECT_EQ(line, "0.05 0.05 0.1 0.1");
  std::getline(out, line);
  EXPECT_EQ(line, "0 1 1 2");  // grid 1's tet 0 follows grid 0's two tets
  std::getline(out, line);
  EXPECT_EQ(line, "0 0 0 1");
  std::getline(out, line);
  EXPECT_EQ(line, "0 1 1 0");
  // Each cell's corners and vertex scalars, in the mesh's vertex order.
  const std::pair<int, int> cells[] = {{0, 0}, {0, 1}, {0, 1}, {1, 0}};
  for (const auto& [v, t] : cells) {
    std::ostringstream points, scalars;
    for (int k = 0; k < 4; ++k) {
      const int32_t p = volumes[size_t(v)].mesh.tets[size_t(t)][size_t(k)];
      const glm::dvec3 x = volumes[size_t(v)].mesh.points[size_t(p)];
      points << (k ? " " : "") << x.x << ' ' << x.y << ' ' << x.z;  // %g, as the script prints
      scalars << (k ? " " : "") << volumes[size_t(v)].scalar[size_t(p)];
    }
    std::getline(out, line);
    EXPECT_EQ(line, points.str());
    std::getline(out, line);
    EXPECT_EQ(line, scalars.str());
  }
  fs::remove(file);
  fs::remove(py);
}

TEST(VtuWriter, UnwritableTargetFailsCleanlyAndLeavesNothing) {
  const fs::path file = fs::temp_directory_path() / "vkvr_no_such_folder" / "cells.vtu";
  EXPECT_THROW(writeCellsVtu(file, twoVolumes(), {{1, 0.05, {{0, 0}}}}), InputError);
  EXPECT_FALSE(fs::exists(file.parent_path()));
}

TEST(VtuWriter, NoBlobsIsAnEmptyGrid) {
  const fs::path file = fs::temp_directory_path() / "vkvr_vtu_writer_empty.vtu";
  writeCellsVtu(file, twoVolumes(), {});
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("NumberOfPoints=\"0\" NumberOfCells=\"0\""), std::string::npos);
  fs::remove(file);
}

}  // namespace
}  // namespace vkvr::harness
