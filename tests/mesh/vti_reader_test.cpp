// readVti on files written by VTK's vtkXMLImageDataWriter
// (tests/mesh/writers/vtk_xml_files.py: an ImageData with an offset extent,
// a negative spacing and a Direction matrix, five point arrays and a cell
// array, in every encoding; VTK's wavelet as three pieces) against VTK's own
// GetPoint and arrays; and damaged files, each error naming the XML element.
#include <gtest/gtest.h>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

const test::WriterRun& vtkWriters() { return test::runWriter("vtk_xml_files.py"); }

TEST(VtiWrittenByVtk, EveryEncodingReadsAsWritten) {
  const test::WriterRun& run = vtkWriters();
  ASSERT_TRUE(run.error.empty()) << run.error;
  int files = 0;
  for (const auto& f : run.manifest["files"]) {
    const fs::path path = run.dir / f["path"].get<std::string>();
    if (path.extension() != ".vti") continue;
    ++files;
    const RegularGrid g = readVti(path);
    EXPECT_FALSE(g.rectilinear);
    test::expectAsWritten(g, f);
  }
  EXPECT_EQ(files, 8);  // seven encodings and the wavelet in pieces
}

TEST(VtiWrittenByVtk, DirectionAndNegativeSpacingPlaceTheLattice) {
  const test::WriterRun& run = vtkWriters();
  ASSERT_TRUE(run.error.empty()) << run.error;
  // Extent 2..5, -1..1, 3..6; Origin (1.5, -2, 0.25); Spacing (0.5, 2, -1.25);
  // Direction rows (0 -1 0) (1 0 0) (0 0 -1): sample 0 at Origin + D (1, -2, -3.75).
  const RegularGrid g = readVti(run.dir / "vti_ascii.vti");
  EXPECT_EQ(g.point(0, 0, 0), glm::dvec3(3.5, -1.0, 4.0));
  EXPECT_EQ(g.coords[0], (std::vector<double>{0, 0.5, 1, 1.5}));
  EXPECT_EQ(g.axes[0], glm::dvec3(0, 1, 0));
  EXPECT_EQ(g.axes[1], glm::dvec3(-1, 0, 0));
  EXPECT_EQ(g.axes[2], glm::dvec3(0, 0, 1));  // -Direction's column, the spacing being negative
}

TEST(VtiWrittenByVtk, PiecesAreGatheredOverTheWholeExtent) {
  const test::WriterRun& run = vtkWriters();
  ASSERT_TRUE(run.error.empty()) << run.error;
  const std::string text = test::readText(run.dir / "wavelet_pieces.vti");
  size_t pieces = 0;
  for (size_t at = text.find("<Piece"); at != std::string::npos; at = text.find("<Piece", at + 1)) ++pieces;
  EXPECT_EQ(pieces, 3u);
  const RegularGrid g = readVti(run.dir / "wavelet_pieces.vti");
  EXPECT_EQ(g.dims, (std::array<int, 3>{6, 5, 6}));
}

// ---- damaged files --------------------------------------------------------------

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

std::string refused(const std::string& name, const std::string& text, std::initializer_list<std::string> parts) {
  const fs::path file = test::writeTemp(name, text);
  return test::expectInputError([&] { readVti(file); }, file.string(), parts);
}

TEST(VtiReader, DamagedFilesNameTheElement) {
  const test::WriterRun& run = vtkWriters();
  ASSERT_TRUE(run.error.empty()) << run.error;
  const std::string ascii = test::readText(run.dir / "vti_ascii.vti");
  refused("type.vti", replaced(ascii, "type=\"ImageData\"", "type=\"PolyData\""), {"byte", "ImageData"});
  refused("extent.vti", replaced(ascii, "WholeExtent=\"2 5 -1 1 3 6\"", "WholeExtent=\"2 5 -1 1 3\""),
          {"<ImageData> at byte", "WholeExtent"});
  refused("flat.vti", replaced(replaced(ascii, "WholeExtent=\"2 5 -1 1 3 6\"", "WholeExtent=\"2 5 -1 1 3 3\""),
                               "Extent=\"2 5 -1 1 3 6\"", "Extent=\"2 5 -1 1 3 3\""),
          {"<ImageData> at byte", "no volume cells"});
  refused("outside.vti", replaced(ascii, "<Piece Extent=\"2 5 -1 1 3 6\"", "<Piece Extent=\"2 6 -1 1 3 6\""),
          {"<Piece> at byte", "outside the WholeExtent"});
  refused("hole.vti", replaced(ascii, "<Piece Extent=\"2 5 -1 1 3 6\"", "<Piece Extent=\"2 5 -1 1 3 5\""),
          {"<DataArray Name=\"u8\"> at byte", "expected 36 values"});
  // Direction is row-major: a zero first row leaves the j axis's column (0, 0, 0).
  refused("direction.vti", replaced(ascii, "Direction=\"0 -1 0 1 0 0 0 0 -1\"", "Direction=\"0 0 0 1 0 0 0 0 -1\""),
          {"<ImageData> at byte", "step along index axis 1 is zero"});
  refused("spacing.vti", replaced(ascii, "Spacing=\"0.5 2 -1.25\"", "Spacing=\"0.5 nan -1.25\""),
          {"<ImageData> at byte", "Spacing"});
  refused("huge.vti", replaced(replaced(ascii, "WholeExtent=\"2 5 -1 1 3 6\"", "WholeExtent=\"0 4000 0 4000 0 99\""),
                               "<Piece Extent=\"2 5 -1 1 3 6\"", "<Piece Extent=\"0 4000 0 4000 0 99\""),
          {"<ImageData> at byte", "more than a file of"});
  refused("value.vti", replaced(ascii, "RangeMax=\"255\">\n", "RangeMax=\"255\">\n x"), {"byte", "expected a number"});
  refused("cut.vti", ascii.substr(0, ascii.size() / 2), {"byte"});
}

TEST(VtiReader, PiecesMustHoldTheSameArraysAndCoverTheExtent) {
  // Two pieces split along z by hand; the second lacks an array, then a layer.
  auto file = [](const std::string& second, const std::string& secondExtent) {
    return std::string("<VTKFile type=\"ImageData\"><ImageData WholeExtent=\"0 1 0 1 0 2\">") +
           "<Piece Extent=\"0 1 0 1 0 1\"><PointData><DataArray type=\"Float32\" Name=\"s\">" +
           "0 1 2 3 4 5 6 7</DataArray></PointData></Piece><Piece Extent=\"" + secondExtent + "\"><PointData>" +
           second + "</PointData></Piece></ImageData></VTKFile>";
  };
  const fs::path good = test::writeTemp("two.vti", file("<DataArray type=\"Float32\" Name=\"s\">4 5 6 7 8 9 10 11"
                                                        "</DataArray>", "0 1 0 1 1 2"));
  EXPECT_EQ(readVti(good).fields[0].values, (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}));
  refused("lacks.vti", file("", "0 1 0 1 1 2"), {"<Piece> at byte", "every array of the first piece"});
  refused("extra.vti",
          file("<DataArray type=\"Float32\" Name=\"s\">4 5 6 7 8 9 10 11</DataArray>"
               "<DataArray type=\"Float32\" Name=\"t\">4 5 6 7 8 9 10 11</DataArray>", "0 1 0 1 1 2"),
          {"<DataArray Name=\"t\"> at byte", "not present in the first piece"});
  refused("gap.vti", file("<DataArray type=\"Float32\" Name=\"s\">4 5 6 7</DataArray>", "0 1 0 1 1 1"),
          {"<ImageData> at byte", "do not cover the WholeExtent", "no value for sample 8"});
  refused("short.vti", file("<DataArray type=\"Float32\" Name=\"s\">4 5</DataArray>", "0 1 0 0 1 1"),
          {"<ImageData> at byte", "do not cover the WholeExtent", "10 values for 12 samples"});
}

}  // namespace
}  // namespace vkvr
