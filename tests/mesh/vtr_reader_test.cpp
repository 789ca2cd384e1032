// readVtr on files written by VTK's vtkXMLRectilinearGridWriter
// (tests/mesh/writers/vtk_xml_files.py: uneven coordinates, a decreasing y
// axis, an offset extent, five point arrays and a cell array, every
// encoding, two pieces) against VTK's GetPoint and arrays; pieces split by
// hand; damaged coordinates.
#include <gtest/gtest.h>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

TEST(VtrWrittenByVtk, EveryEncodingReadsAsWritten) {
  const test::WriterRun& run = test::runWriter("vtk_xml_files.py");
  ASSERT_TRUE(run.error.empty()) << run.error;
  int files = 0;
  for (const auto& f : run.manifest["files"]) {
    const fs::path path = run.dir / f["path"].get<std::string>();
    if (path.extension() != ".vtr") continue;
    ++files;
    const RegularGrid g = readVtr(path);
    EXPECT_TRUE(g.rectilinear);
    test::expectAsWritten(g, f);
  }
  EXPECT_EQ(files, 8);  // seven encodings and the two-piece file
}

TEST(VtrWrittenByVtk, DecreasingAxisFoldsIntoTheAxes) {
  const test::WriterRun& run = test::runWriter("vtk_xml_files.py");
  ASSERT_TRUE(run.error.empty()) << run.error;
  const RegularGrid g = readVtr(run.dir / "vtr_binary.vtr");
  EXPECT_EQ(g.coords[0], (std::vector<double>{0.0, 0.5, 2.0, 2.25}));
  EXPECT_EQ(g.coords[1], (std::vector<double>{-3.0, -1.0, 4.5}));  // y written 3, 1, -4.5
  EXPECT_EQ(g.axes[1], glm::dvec3(0, -1, 0));
  EXPECT_EQ(g.point(0, 2, 1), glm::dvec3(0.0, -4.5, 10.0));
}

std::string vtr(const std::string& pieces, const std::string& whole = "0 1 0 1 0 2") {
  return "<VTKFile type=\"RectilinearGrid\"><RectilinearGrid WholeExtent=\"" + whole + "\">" + pieces +
         "</RectilinearGrid></VTKFile>";
}

std::string piece(const std::string& extent, const std::string& x, const std::string& y, const std::string& z,
                  const std::string& values) {
  auto da = [](const std::string& name, const std::string& v) {
    return "<DataArray type=\"Float64\" Name=\"" + name + "\">" + v + "</DataArray>";
  };
  return "<Piece Extent=\"" + extent + "\"><PointData>" + da("s", values) + "</PointData><Coordinates>" +
         da("x", x) + da("y", y) + da("z", z) + "</Coordinates></Piece>";
}

std::string refused(const std::string& name, const std::string& text, std::initializer_list<std::string> parts) {
  const fs::path file = test::writeTemp(name, text);
  return test::expectInputError([&] { readVtr(file); }, file.string(), parts);
}

TEST(VtrReader, PiecesShareCoordinatesWhereTheyMeet) {
  const fs::path file = test::writeTemp(
      "split.vtr", vtr(piece("0 1 0 1 0 1", "0 1", "0 2", "0 0.5", "0 1 2 3 4 5 6 7") +
                       piece("0 1 0 1 1 2", "0 1", "0 2", "0.5 4", "4 5 6 7 8 9 10 11")));
  const RegularGrid g = readVtr(file);
  EXPECT_EQ(g.coords[2], (std::vector<double>{0.0, 0.5, 4.0}));
  EXPECT_EQ(g.fields[0].values, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  refused("disagree.vtr",
          vtr(piece("0 1 0 1 0 1", "0 1", "0 2", "0 0.5", "0 1 2 3 4 5 6 7") +
              piece("0 1 0 1 1 2", "0 1", "0 2", "0.75 4", "4 5 6 7 8 9 10 11")),
          {"<DataArray Name=\"z\"> at byte", "z coordinate 1 of the WholeExtent differs"});
  refused("missing.vtr", vtr(piece("0 1 0 1 0 1", "0 1", "0 2", "0 0.5", "0 1 2 3 4 5 6 7")),
          {"<RectilinearGrid> at byte", "z coordinate 2 of the WholeExtent is in no piece"});
  refused("zigzag.vtr", vtr(piece("0 1 0 1 0 2", "0 1", "0 2", "0 4 1", "0 1 2 3 4 5 6 7 8 9 10 11")),
          {"<RectilinearGrid> at byte", "strictly monotonic"});
  refused("nan.vtr", vtr(piece("0 1 0 1 0 2", "0 nan", "0 2", "0 1 2", "0 1 2 3 4 5 6 7 8 9 10 11")),
          {"<DataArray Name=\"x\"> at byte", "non-finite coordinate"});
  refused("count.vtr", vtr(piece("0 1 0 1 0 2", "0 1 2", "0 2", "0 1 2", "0 1 2 3 4 5 6 7 8 9 10 11")),
          {"<DataArray Name=\"x\"> at byte", "expected 2 values"});
  refused("nocoords.vtr", vtr("<Piece Extent=\"0 1 0 1 0 2\"></Piece>"), {"<Piece> at byte", "no <Coordinates>"});
}

}  // namespace
}  // namespace vkvr
