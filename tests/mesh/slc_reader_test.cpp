// readSlc against VTK's own vtkSLCReader (tests/mesh/writers/vtk_read.py):
// the real neghip.slc of VTK's test data (../shared/data/ironprot_pt_reference)
// and SLC files this test encodes (raw and run-length, literal and repeated
// runs, an icon, uneven spacing), read by both; damaged files located.
#include <gtest/gtest.h>

#include "mesh/lattice_test_util.h"
#include "mesh/mesh_test_util.h"
#include "mesh/readers.h"
#include "util/error.h"

namespace vkvr {
namespace {

namespace fs = std::filesystem;

const fs::path kNeghip = test::sharedData("ironprot_pt_reference/neghip.slc");

struct Slc {
  std::array<int, 3> dims{5, 4, 3};
  std::string spacing = "0.5 2.0 1.5";
  int compression = 1;
  std::vector<uint8_t> values;  // x fastest
};

// The SLC layout vtkSLCReader reads: header, a 2 x 2 icon, then the slices,
// run-length coded as runs of up to 127 equal bytes or literal stretches.
std::string encode(const Slc& v) {
  std::string s = "11111\n" + std::to_string(v.dims[0]) + " " + std::to_string(v.dims[1]) + " " +
                  std::to_string(v.dims[2]) + " 8\n" + v.spacing + "\n1 6 0 " + std::to_string(v.compression) +
                  "\n2 2 X" + std::string(12, '\x07');
  const size_t plane = size_t(v.dims[0] * v.dims[1]);
  for (int z = 0; z < v.dims[2]; ++z) {
    const uint8_t* p = v.values.data() + size_t(z) * plane;
    if (v.compression == 0) {
      s.append(reinterpret_cast<const char*>(p), plane);
      continue;
    }
    std::string code;
    for (size_t i = 0; i < plane;) {
      size_t run = 1;
      while (i + run < plane && run < 127 && p[i + run] == p[i]) ++run;
      if (run >= 3) {
        code += char(run);
        code += char(p[i]);
      } else {
        size_t lit = 0;
        while (i + lit < plane && lit < 127 && !(i + lit + 2 < plane && p[i + lit] == p[i + lit + 1] &&
                                                 p[i + lit] == p[i + lit + 2]))
          ++lit;
        code += char(0x80 | lit);
        code.append(reinterpret_cast<const char*>(p + i), lit);
        run = lit;
      }
      i += run;
    }
    code += '\0';
    s += std::to_string(code.size()) + " X" + code;
  }
  return s;
}

Slc pattern(int compression) {
  Slc v;
  v.compression = compression;
  for (int k = 0; k < 60; ++k) v.values.push_back(uint8_t(k < 20 ? 200 : k % 7 == 0 ? 0 : (k * 37) % 256));
  return v;
}

void expectAsVtkReadsIt(const RegularGrid& g, const nlohmann::json& vtk, const fs::path& values) {
  EXPECT_EQ(g.dims, (std::array<int, 3>{vtk["dims"][0], vtk["dims"][1], vtk["dims"][2]}));
  EXPECT_EQ(g.sampleType, vtk["type"].get<std::string>());
  const int nx = g.dims[0] - 1, ny = g.dims[1] - 1, nz = g.dims[2] - 1;
  EXPECT_EQ(g.point(0, 0, 0), glm::dvec3(vtk["first"][0], vtk["first"][1], vtk["first"][2]));
  EXPECT_EQ(g.point(nx, ny, nz), glm::dvec3(vtk["last"][0], vtk["last"][1], vtk["last"][2]));
  for (int a = 0; a < 3; ++a) EXPECT_EQ(g.coords[size_t(a)][1], vtk["spacing"][size_t(a)].get<double>());
  ASSERT_EQ(g.fields.size(), 1u);
  EXPECT_EQ(g.fields[0].name, "scalar");
  EXPECT_EQ(g.fields[0].values, test::readDoubles(values));
}

TEST(SlcReader, EncodedFilesReadAsVtkReadsThem) {
  const fs::path rle = test::writeTemp("rle.slc", encode(pattern(1)));
  const fs::path raw = test::writeTemp("raw.slc", encode(pattern(0)));
  const test::WriterRun& run = test::runWriter("vtk_read.py", rle.string() + " " + raw.string());
  ASSERT_TRUE(run.error.empty()) << run.error;
  const std::vector<uint8_t> written = pattern(1).values;
  const std::vector<double> expected(written.begin(), written.end());
  for (int n = 0; n < 2; ++n) {
    const fs::path file = n == 0 ? rle : raw;
    SCOPED_TRACE(file.string());
    const RegularGrid g = readSlc(file);
    expectAsVtkReadsIt(g, run.manifest["files"][size_t(n)], run.dir / (std::to_string(n) + ".f64"));
    EXPECT_EQ(g.fields[0].values, expected);
    EXPECT_EQ(g.point(4, 3, 2), glm::dvec3(2.0, 6.0, 3.0));
  }
}

TEST(SlcRealData, NeghipReadsAsVtkReadsIt) {
  if (!fs::exists(kNeghip)) GTEST_SKIP() << "no shared data " << kNeghip;
  const test::WriterRun& run = test::runWriter("vtk_read.py", kNeghip.string());
  ASSERT_TRUE(run.error.empty()) << run.error;
  const RegularGrid g = readSlc(kNeghip);
  // PROVENANCE.md: header 11111 / 66 66 66 8; run-length coded slices.
  EXPECT_EQ(g.dims, (std::array<int, 3>{66, 66, 66}));
  EXPECT_EQ(g.origin, glm::dvec3(0.0));
  expectAsVtkReadsIt(g, run.manifest["files"][0], run.dir / "0.f64");
  const auto [lo, hi] = std::minmax_element(g.fields[0].values.begin(), g.fields[0].values.end());
  EXPECT_EQ(*lo, 0.0);
  EXPECT_GT(*hi, 200.0);
}

std::string refused(const std::string& name, const std::string& text, std::initializer_list<std::string> parts) {
  const fs::path file = test::writeTemp(name, text);
  return test::expectInputError([&] { readSlc(file); }, file.string(), parts);
}

TEST(SlcReader, DamagedFilesAreLocated) {
  const std::string good = encode(pattern(1));
  refused("magic.slc", "11112\n" + good.substr(6), {"line 1", "11111"});
  Slc bits = pattern(1);
  std::string b = encode(bits);
  refused("bits.slc", b.replace(b.find(" 8\n"), 3, " 16\n"), {"line 2", "8-bit"});
  b = encode(bits);
  refused("compression.slc", b.replace(b.find("1 6 0 1"), 7, "1 6 0 2"), {"line 4", "data compression 2"});
  refused("cut.slc", good.substr(0, good.size() - 10), {"byte"});
  refused("icon.slc", good.substr(0, good.find(" X") + 5), {"byte", "icon"});
  // The first slice's first run made longer than the slice.
  b = good;
  const size_t slice = b.find(" X", b.find(" X") + 2) + 2;
  b[slice] = char(0x7f);
  refused("run.slc", b, {"byte " + std::to_string(slice), "slice 0", "runs past"});
  Slc flat = pattern(1);
  flat.dims = {5, 4, 1};
  refused("flat.slc", encode(flat), {"line 2", "no volume cells"});
  refused("huge.slc", "11111\n10000 10000 20 8\n1 1 1\n1 6 0 0\n0 0 X", {"line 2", "more than the"});
  refused("spacing.slc", "11111\n2 2 2 8\n1 0 1\n1 6 0 0\n0 0 X12345678", {"line 3", "zero"});
}

}  // namespace
}  // namespace vkvr
